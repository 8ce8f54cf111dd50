#pragma once
// A ParamSource that records every key a settings reader asks for, over the shipped YAML files:
// a key in a file that no reader asks for is a setting the node silently ignores (a typo, or a
// copy the batch runner would read and the node not).
#include <set>
#include <string>

#include "aerial_phri/common/yaml_param_source.h"

namespace aerial_phri {
namespace test {

class RecordingParamSource : public ParamSource {
 public:
  explicit RecordingParamSource(const YamlParamSource& base) : base_(base) {}
  bool has(const std::string& k) const override { return asked(k), base_.has(k); }
  bool get(const std::string& k, double* v) const override { return asked(k), base_.get(k, v); }
  bool get(const std::string& k, int* v) const override { return asked(k), base_.get(k, v); }
  bool get(const std::string& k, bool* v) const override { return asked(k), base_.get(k, v); }
  bool get(const std::string& k, std::string* v) const override { return asked(k), base_.get(k, v); }
  bool get(const std::string& k, std::vector<double>* v) const override { return asked(k), base_.get(k, v); }
  std::string where() const override { return base_.where(); }
  /// The keys of the files nobody asked for.
  std::set<std::string> unasked() const {
    std::set<std::string> out;
    for (const std::string& k : base_.keys())
      if (!asked_.count(k)) out.insert(k);
    return out;
  }

 private:
  bool asked(const std::string& k) const {
    asked_.insert(k);
    return true;
  }
  const YamlParamSource& base_;
  mutable std::set<std::string> asked_;
};

}  // namespace test
}  // namespace aerial_phri
