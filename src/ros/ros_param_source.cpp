// RosParamSource: NodeHandle::getParam, with a present key of the wrong type refused by name
// (NodeHandle::param would silently keep the default).
#include "aerial_phri/ros/ros_param_source.h"

#include <XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

namespace aerial_phri {

namespace {
bool fetch(const ros::NodeHandle& nh, const std::string& key, XmlRpc::XmlRpcValue* v) {
  return nh.hasParam(key) && nh.getParam(key, *v);
}
YAML::Node toYaml(XmlRpc::XmlRpcValue& x, const ParamSource& src, const std::string& key) {
  switch (x.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(x));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(x));
    case XmlRpc::XmlRpcValue::TypeDouble:  // yaml-cpp writes max_digits10: read back to the bit
      return YAML::Node(static_cast<double>(x));
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(x));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node n(YAML::NodeType::Sequence);
      for (int i = 0; i < x.size(); ++i) n.push_back(toYaml(x[i], src, key + "[" + std::to_string(i) + "]"));
      return n;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node n(YAML::NodeType::Map);
      for (auto it = x.begin(); it != x.end(); ++it) n[it->first] = toYaml(it->second, src, key + "/" + it->first);
      return n;
    }
    default:
      src.fail(key, "has a type YAML files cannot hold (date or binary)");
  }
}

}  // namespace

bool RosParamSource::getTree(const std::string& key, YAML::Node* tree) const {
  XmlRpc::XmlRpcValue x;
  if (!fetch(nh_, key, &x)) return false;
  *tree = toYaml(x, *this, key);
  return true;
}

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
