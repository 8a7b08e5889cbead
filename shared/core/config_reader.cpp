#include "shared/core/config_reader.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

namespace tandem::core {

Check<std::string> one_of(std::vector<std::string> choices) {
  std::string words = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    words += (i ? ", " : "") + choices[i];
  }
  return {[choices](const std::string& v) {
            for (const auto& c : choices) {
              if (c == v) return true;
            }
            return false;
          },
          words};
}

Check<std::string> not_empty() {
  return {[](const std::string& v) { return !v.empty(); }, "a non-empty string"};
}

template <>
std::string type_words<double>() {
  return "a number";
}
template <>
std::string type_words<float>() {
  return "a number";
}
template <>
std::string type_words<int>() {
  return "an integer";
}
template <>
std::string type_words<unsigned>() {
  return "a non-negative integer";
}
template <>
std::string type_words<std::uint64_t>() {
  return "a non-negative integer";
}
template <>
std::string type_words<bool>() {
  return "true or false";
}
template <>
std::string type_words<std::string>() {
  return "a string";
}
template <>
std::string type_words<std::vector<double>>() {
  return "a list of numbers";
}
template <>
std::string type_words<std::vector<std::string>>() {
  return "a list of strings";
}
template <>
std::string type_words<std::vector<std::vector<double>>>() {
  return "a list of lists of numbers";
}

ConfigReader::ConfigReader(YAML::Node node, std::string file, std::string prefix,
                           std::shared_ptr<std::set<std::string>> consumed)
    : node_(std::move(node)), file_(std::move(file)), prefix_(std::move(prefix)), consumed_(std::move(consumed)) {}

ConfigReader ConfigReader::from_string(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    throw ConfigError(origin + ": expected a mapping of keys to values at the top level");
  }
  return ConfigReader(root, origin, "", std::make_shared<std::set<std::string>>());
}

ConfigReader ConfigReader::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(path + ": cannot open the file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

std::string ConfigReader::resolve_path(const std::string& path) const {
  if (path.empty() || path.front() == '/') return path;
  const auto slash = file_.find_last_of('/');
  if (slash == std::string::npos) return path;
  return file_.substr(0, slash + 1) + path;
}

std::string ConfigReader::path_of(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

std::string ConfigReader::where(const YAML::Node& node) const {
  const auto mark = node.Mark();
  if (mark.line < 0) return file_;
  return file_ + ":" + std::to_string(mark.line + 1);
}

void ConfigReader::fail(const std::string& key, const std::string& expected) const {
  const YAML::Node value = node_[key];
  std::string got;
  if (value && value.IsScalar()) {
    got = ", got '" + value.Scalar() + "'";
  } else if (value && value.IsSequence()) {
    got = ", got a list";
  } else if (value && value.IsMap()) {
    got = ", got a mapping";
  }
  throw ConfigError((value ? where(value) : file_) + ": key '" + path_of(key) + "': expected " + expected + got);
}

bool ConfigReader::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

ConfigReader ConfigReader::section(const std::string& key) {
  consumed_->insert(path_of(key));
  YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  if (!child || child.IsNull()) {
    return ConfigReader(YAML::Node(YAML::NodeType::Map), file_, path_of(key), consumed_);
  }
  if (!child.IsMap()) {
    fail(key, "a mapping of keys to values");
  }
  return ConfigReader(child, file_, path_of(key), consumed_);
}

std::vector<ConfigReader> ConfigReader::list(const std::string& key) {
  consumed_->insert(path_of(key));
  std::vector<ConfigReader> items;
  const YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  if (!child || child.IsNull()) return items;
  if (!child.IsSequence()) fail(key, "a list of mappings");
  for (std::size_t i = 0; i < child.size(); ++i) {
    const std::string item_path = path_of(key) + "[" + std::to_string(i) + "]";
    if (!child[i].IsMap()) {
      throw ConfigError(where(child[i]) + ": key '" + item_path + "': expected a mapping of keys to values");
    }
    consumed_->insert(item_path);
    items.push_back(ConfigReader(child[i], file_, item_path, consumed_));
  }
  return items;
}

namespace {
template <class T>
bool finite_if_number(const T&) {
  return true;
}
bool finite_if_number(const double& v) { return std::isfinite(v); }
bool finite_if_number(const float& v) { return std::isfinite(v); }
bool finite_if_number(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}
bool finite_if_number(const std::vector<std::vector<double>>& v) {
  for (const auto& row : v) {
    if (!finite_if_number(row)) return false;
  }
  return true;
}
}  // namespace

template <class T>
void ConfigReader::read_impl(const std::string& key, T& value, const Check<T>* check, bool mandatory) {
  consumed_->insert(path_of(key));
  const YAML::Node child = node_.IsMap() ? node_[key] : YAML::Node();
  if (!child || child.IsNull()) {
    if (mandatory) {
      throw ConfigError(file_ + ": key '" + path_of(key) + "' is missing: expected " +
                        (check ? check->expected : type_words<T>()));
    }
    return;
  }
  T parsed{};
  try {
    parsed = child.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, type_words<T>());
  }
  if (!finite_if_number(parsed)) {
    fail(key, "a finite number");
  }
  if (check && !check->ok(parsed)) {
    fail(key, check->expected);
  }
  value = parsed;
}

void ConfigReader::check_unknown(const YAML::Node& node, const std::string& prefix) const {
  for (const auto& kv : node) {
    // A key must be a plain word: "{[a, b]: 1}" or "? {a: 1}" is no setting.
    if (!kv.first.IsScalar()) {
      throw ConfigError(where(kv.first) + ": a key" + (prefix.empty() ? "" : " in '" + prefix + "'") +
                        " that is not a plain word (a list or a mapping used as a key)");
    }
    const std::string key = kv.first.Scalar();
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    if (consumed_->count(path) == 0) {
      throw ConfigError(where(kv.first) + ": unknown key '" + path +
                        "' (misspelt, or not a setting of this component)");
    }
    if (kv.second.IsMap()) {
      check_unknown(kv.second, path);
    } else if (kv.second.IsSequence()) {
      for (std::size_t i = 0; i < kv.second.size(); ++i) {
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        if (kv.second[i].IsMap() && consumed_->count(item_path)) {
          check_unknown(kv.second[i], item_path);
        }
      }
    }
  }
}

void ConfigReader::finish() const {
  if (node_.IsMap()) {
    check_unknown(node_, prefix_);
  }
}

#define TANDEM_CONFIG_TYPE(T) template void ConfigReader::read_impl<T>(const std::string&, T&, const Check<T>*, bool);

TANDEM_CONFIG_TYPE(double)
TANDEM_CONFIG_TYPE(float)
TANDEM_CONFIG_TYPE(int)
TANDEM_CONFIG_TYPE(unsigned)
TANDEM_CONFIG_TYPE(std::uint64_t)
TANDEM_CONFIG_TYPE(bool)
TANDEM_CONFIG_TYPE(std::string)
TANDEM_CONFIG_TYPE(std::vector<double>)
TANDEM_CONFIG_TYPE(std::vector<std::string>)
TANDEM_CONFIG_TYPE(std::vector<std::vector<double>>)
#undef TANDEM_CONFIG_TYPE

}  // namespace tandem::core
