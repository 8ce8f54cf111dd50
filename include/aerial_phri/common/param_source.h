#pragma once
/**
 * @file param_source.h
 * @brief Where a participant's settings come from, without saying how: the ROS parameter server
 *        (a node: aerial_phri/ros/ros_param_source.h) or the same YAML files loaded directly (the
 *        batch runner, Python: yaml_param_source.h). Each settings struct is read by one function
 *        over this interface, so a node and the batch runner cannot disagree on a key or a default.
 *
 * Keys are relative paths as `rosparam load` makes them of a YAML map ("a/b/c"). A missing key
 * leaves the value as it was (the struct's default); a present key of the wrong type throws
 * std::runtime_error naming where() and the key.
 */
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}  // namespace YAML

namespace aerial_phri {

class ParamSource {
 public:
  virtual ~ParamSource() = default;
  virtual bool has(const std::string& key) const = 0;
  /// Each: false if `key` is absent (*v untouched); throws naming the key if it has another type.
  /// An integer is read as a double as rosparam does.
  virtual bool get(const std::string& key, double* v) const = 0;
  virtual bool get(const std::string& key, int* v) const = 0;
  virtual bool get(const std::string& key, bool* v) const = 0;
  virtual bool get(const std::string& key, std::string* v) const = 0;
  virtual bool get(const std::string& key, std::vector<double>* v) const = 0;
  /// The whole value at `key` as YAML (maps, lists of maps: e.g. a virtual environment's walls),
  /// the types as rosparam holds them; false if absent. Default: throws (a source without trees).
  virtual bool getTree(const std::string& key, YAML::Node* tree) const;
  /// Where the keys live, for messages: a node's namespace ("/hex/controller") or a file list.
  virtual std::string where() const = 0;

  /// A view of the keys under `prefix/` (sub-maps such as "loss_of_control").
  std::unique_ptr<ParamSource> under(const std::string& prefix) const;

  /// Throws std::runtime_error "<where()>: `<key>` <what>" (a settings reader's refusal).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(where() + ": `" + key + "` " + what);
  }
};

}  // namespace aerial_phri
