// YamlParamSource: YAML files flattened to "a/b/c" keys, as rosparam load makes them.
#include "aerial_phri/common/yaml_param_source.h"

#include <sstream>
#include <stdexcept>

namespace aerial_phri {

void YamlParamSource::load(const std::string& path, const std::string& ns) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  if (root.IsNull()) return;  // an empty file sets nothing (rosparam load does the same)
  if (!root.IsMap()) throw std::runtime_error(path + " must be a YAML map");
  files_.push_back(path);
  flatten(root, ns, path);
}

void YamlParamSource::flatten(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      flatten(kv.second, key.empty() ? k : key + "/" + k, file);
    }
    return;
  }
  // A key set again replaces the old leaf, and so does a map over an old leaf's sub-keys: drop
  // leaves below this key first (rosparam replaces the whole value).
  const std::string below = key + "/";
  for (auto it = leaves_.lower_bound(below); it != leaves_.end() && it->first.compare(0, below.size(), below) == 0;)
    it = leaves_.erase(it);
  leaves_[key] = Leaf{n, file};
}

void YamlParamSource::set(const std::string& key, const std::string& yaml_value) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml_value);
  } catch (const std::exception& e) {
    throw std::runtime_error("`" + key + "`: `" + yaml_value + "` is not a YAML value: " + e.what());
  }
  flatten(n, key, "");
}

void YamlParamSource::set(const std::string& key, double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  set(key, s.str());
}

void YamlParamSource::set(const std::string& key, bool v) { set(key, std::string(v ? "true" : "false")); }

const YamlParamSource::Leaf* YamlParamSource::leaf(const std::string& key) const {
  auto it = leaves_.find(key);
  if (it == leaves_.end()) return nullptr;
  read_.insert(key);
  return &it->second;
}

namespace {
[[noreturn]] void wrongType(const std::string& file, const std::string& key, const char* what) {
  throw std::runtime_error((file.empty() ? std::string("override") : file) + ": `" + key + "` must be " + what);
}
}  // namespace

bool YamlParamSource::get(const std::string& key, double* v) const {
  const Leaf* l = leaf(key);
  if (!l) return false;
  try {
    if (!l->node.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    *v = l->node.as<double>();
  } catch (const YAML::Exception&) {
    wrongType(l->file, key, "a number");
  }
  return true;
}

bool YamlParamSource::get(const std::string& key, int* v) const {
  const Leaf* l = leaf(key);
  if (!l) return false;
  try {
    if (!l->node.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    *v = l->node.as<int>();
  } catch (const YAML::Exception&) {
    wrongType(l->file, key, "an integer");
  }
  return true;
}

bool YamlParamSource::get(const std::string& key, bool* v) const {
  const Leaf* l = leaf(key);
  if (!l) return false;
  try {
    if (!l->node.IsScalar()) throw YAML::Exception(YAML::Mark(), "");
    *v = l->node.as<bool>();
  } catch (const YAML::Exception&) {
    wrongType(l->file, key, "true or false");
  }
  return true;
}

bool YamlParamSource::get(const std::string& key, std::string* v) const {
  const Leaf* l = leaf(key);
  if (!l) return false;
  if (!l->node.IsScalar()) wrongType(l->file, key, "a string");
  *v = l->node.as<std::string>();
  return true;
}

bool YamlParamSource::get(const std::string& key, std::vector<double>* v) const {
  const Leaf* l = leaf(key);
  if (!l) return false;
  std::vector<double> out;
  try {
    if (!l->node.IsSequence()) throw YAML::Exception(YAML::Mark(), "");
    for (const auto& x : l->node) out.push_back(x.as<double>());
  } catch (const YAML::Exception&) {
    wrongType(l->file, key, "a list of numbers");
  }
  *v = out;
  return true;
}

bool YamlParamSource::getTree(const std::string& key, YAML::Node* tree) const {
  if (const Leaf* l = leaf(key)) {  // a scalar or a list (of maps, too: flatten keeps lists whole)
    *tree = YAML::Clone(l->node);
    return true;
  }
  // A map: rebuilt from the leaves below key/ (rosparam get returns the same dictionary).
  const std::string below = key.empty() ? "" : key + "/";
  YAML::Node root(YAML::NodeType::Map);
  bool any = false;
  for (auto it = leaves_.lower_bound(below); it != leaves_.end() && it->first.compare(0, below.size(), below) == 0; ++it) {
    read_.insert(it->first);
    any = true;
    const std::string rest = it->first.substr(below.size());
    YAML::Node n = root;
    size_t from = 0;
    for (size_t slash = rest.find('/'); slash != std::string::npos; slash = rest.find('/', from)) {
      const std::string part = rest.substr(from, slash - from);
      if (!n[part]) n[part] = YAML::Node(YAML::NodeType::Map);
      n.reset(n[part]);  // reset: descend (operator= would assign into the parent's child)
      from = slash + 1;
    }
    n[rest.substr(from)] = YAML::Clone(it->second.node);
  }
  if (!any) return false;
  *tree = root;
  return true;
}

std::string YamlParamSource::where() const {
  if (files_.empty()) return "(no file)";
  std::string s = files_[0];
  for (size_t i = 1; i < files_.size(); ++i) s += " + " + files_[i];
  return s;
}

std::vector<std::string> YamlParamSource::keys() const {
  std::vector<std::string> k;
  for (const auto& kv : leaves_) k.push_back(kv.first);
  return k;
}

std::vector<std::string> YamlParamSource::unreadOverrides() const {
  std::vector<std::string> k;
  for (const auto& kv : leaves_)
    if (kv.second.file.empty() && read_.count(kv.first) == 0) k.push_back(kv.first);
  return k;
}

}  // namespace aerial_phri
