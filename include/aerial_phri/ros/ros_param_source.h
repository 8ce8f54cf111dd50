#pragma once
/**
 * @file ros_param_source.h
 * @brief ParamSource over a node's parameters (a NodeHandle's namespace, usually the private
 *        one): the nodes read their settings through the same functions as the batch runner.
 */
#include <string>

#include <ros/node_handle.h>

#include "aerial_phri/common/param_source.h"

namespace aerial_phri {

class RosParamSource : public ParamSource {
 public:
  explicit RosParamSource(const ros::NodeHandle& nh) : nh_(nh) {}
  bool has(const std::string& key) const override { return nh_.hasParam(key); }
  bool get(const std::string& key, double* v) const override;
  bool get(const std::string& key, int* v) const override;
  bool get(const std::string& key, bool* v) const override;
  bool get(const std::string& key, std::string* v) const override;
  bool get(const std::string& key, std::vector<double>* v) const override;
  /// XmlRpc (as rosparam load made it of the YAML file) -> YAML, doubles to the bit.
  bool getTree(const std::string& key, YAML::Node* tree) const override;
  std::string where() const override { return nh_.getNamespace(); }

 private:
  ros::NodeHandle nh_;
};

}  // namespace aerial_phri
