#pragma once
/**
 * @file yaml_param_source.h
 * @brief ParamSource over YAML files loaded directly (the batch runner, the Python API): files
 *        loaded in order into one namespace as `rosparam load` does (a later file's key replaces
 *        an earlier one's), plus explicit overrides (what a launch file sets with <param>).
 */
#include <map>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "aerial_phri/common/param_source.h"

namespace aerial_phri {

class YamlParamSource : public ParamSource {
 public:
  YamlParamSource() = default;
  /// Loads `path` (a YAML map) under `ns` ("" = top level, "a/b" = below a/b); throws
  /// std::runtime_error naming the file if it cannot be read or is not a map.
  void load(const std::string& path, const std::string& ns = "");
  /// Sets `key` to a YAML scalar or sequence given as text ("0.9", "true", "[1, 2, 3]").
  void set(const std::string& key, const std::string& yaml_value);
  void set(const std::string& key, double v);
  void set(const std::string& key, bool v);

  bool has(const std::string& key) const override { return leaves_.count(key) > 0; }
  bool get(const std::string& key, double* v) const override;
  bool get(const std::string& key, int* v) const override;
  bool get(const std::string& key, bool* v) const override;
  bool get(const std::string& key, std::string* v) const override;
  bool get(const std::string& key, std::vector<double>* v) const override;
  bool getTree(const std::string& key, YAML::Node* tree) const override;
  std::string where() const override;
  /// Every key (sorted), for tests and diagnostics.
  std::vector<std::string> keys() const;
  /// Keys given with set() that no get() has read: an override nobody reads is a typo or a
  /// setting this host does not have (the batch runner refuses it, naming the key).
  std::vector<std::string> unreadOverrides() const;

 private:
  void flatten(const YAML::Node& n, const std::string& key, const std::string& file);
  struct Leaf {
    YAML::Node node;
    std::string file;  // "" for set()
  };
  std::map<std::string, Leaf> leaves_;
  std::vector<std::string> files_;
  mutable std::set<std::string> read_;  // keys get() found
  const Leaf* leaf(const std::string& key) const;
};

}  // namespace aerial_phri
