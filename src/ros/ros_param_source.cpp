// RosParamSource: NodeHandle::getParam, with a present key of the wrong type refused by name
// (NodeHandle::param would silently keep the default).
#include "aerial_phri/ros/ros_param_source.h"

#include <XmlRpcValue.h>

namespace aerial_phri {

namespace {
bool fetch(const ros::NodeHandle& nh, const std::string& key, XmlRpc::XmlRpcValue* v) {
  return nh.hasParam(key) && nh.getParam(key, *v);
}
}  // namespace

bool RosParamSource::get(const std::string& key, double* v) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    *v = static_cast<double>(x);
  else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt)
    *v = static_cast<int>(x);
  else
    fail(key, "must be a number");
  return true;
}

bool RosParamSource::get(const std::string& key, int* v) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  if (x.getType() != XmlRpc::XmlRpcValue::TypeInt) fail(key, "must be an integer");
  *v = static_cast<int>(x);
  return true;
}

bool RosParamSource::get(const std::string& key, bool* v) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  if (x.getType() != XmlRpc::XmlRpcValue::TypeBoolean) fail(key, "must be true or false");
  *v = static_cast<bool>(x);
  return true;
}

bool RosParamSource::get(const std::string& key, std::string* v) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  if (x.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "must be a string");
  *v = static_cast<std::string>(x);
  return true;
}

bool RosParamSource::get(const std::string& key, std::vector<double>* v) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  if (x.getType() != XmlRpc::XmlRpcValue::TypeArray) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (int i = 0; i < x.size(); ++i) {
    if (x[i].getType() == XmlRpc::XmlRpcValue::TypeDouble)
      out.push_back(static_cast<double>(x[i]));
    else if (x[i].getType() == XmlRpc::XmlRpcValue::TypeInt)
      out.push_back(static_cast<int>(x[i]));
    else
      fail(key, "must be a list of numbers");
  }
  *v = out;
  return true;
}

}  // namespace aerial_phri
