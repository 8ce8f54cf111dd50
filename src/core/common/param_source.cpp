// ParamSource::under: a prefixed view, so a reader of a sub-map ("loss_of_control/...") is one
// function whichever host holds the keys.
#include "aerial_phri/common/param_source.h"

#include <yaml-cpp/yaml.h>

namespace aerial_phri {

namespace {

class PrefixedParamSource : public ParamSource {
 public:
  PrefixedParamSource(const ParamSource& base, std::string prefix) : base_(base), prefix_(std::move(prefix)) {}
  bool has(const std::string& key) const override { return base_.has(k(key)); }
  bool get(const std::string& key, double* v) const override { return base_.get(k(key), v); }
  bool get(const std::string& key, int* v) const override { return base_.get(k(key), v); }
  bool get(const std::string& key, bool* v) const override { return base_.get(k(key), v); }
  bool get(const std::string& key, std::string* v) const override { return base_.get(k(key), v); }
  bool get(const std::string& key, std::vector<double>* v) const override { return base_.get(k(key), v); }
  bool getTree(const std::string& key, YAML::Node* tree) const override { return base_.getTree(k(key), tree); }
  // Messages name the full key: the prefix is part of what the user wrote.
  std::string where() const override { return base_.where() + " (" + prefix_ + "/)"; }

 private:
  std::string k(const std::string& key) const { return prefix_ + "/" + key; }
  const ParamSource& base_;
  std::string prefix_;
};

}  // namespace

bool ParamSource::getTree(const std::string& key, YAML::Node*) const {
  throw std::runtime_error(where() + ": `" + key + "`: this parameter source cannot read a map or a list of maps");
}

std::unique_ptr<ParamSource> ParamSource::under(const std::string& prefix) const {
  return std::unique_ptr<ParamSource>(new PrefixedParamSource(*this, prefix));
}

}  // namespace aerial_phri
