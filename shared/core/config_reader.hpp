// Typed, validated configuration from YAML.
//
// A ConfigReader walks one YAML mapping and copies values into the fields of a
// typed struct that already holds the defaults. Every key that is read is
// remembered, so finish() can reject any key that nobody asked for: a typo in
// a config file is an error at start-up, not a silently ignored setting.
// Every error names the file, the full key path and what was expected.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tandem::core {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A predicate on a value plus the words that describe what it accepts
// ("a positive number", "one of loopback, field").
template <class T>
struct Check {
  std::function<bool(const T&)> ok;
  std::string expected;
};

template <class T>
Check<T> positive() {
  return {[](const T& v) { return v > T{0}; }, "a positive number"};
}
template <class T>
Check<T> non_negative() {
  return {[](const T& v) { return v >= T{0}; }, "a number >= 0"};
}
template <class T>
Check<T> in_range(T lo, T hi) {
  return {[lo, hi](const T& v) { return v >= lo && v <= hi; },
          "a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
}
Check<std::string> one_of(std::vector<std::string> choices);
// A list of exactly `n` numbers; `expected` says what they are ("north, east, down").
inline Check<std::vector<double>> has_size(std::size_t n, const std::string& expected) {
  return {[n](const std::vector<double>& v) { return v.size() == n; }, std::to_string(n) + " numbers: " + expected};
}
Check<std::string> not_empty();

class ConfigReader {
 public:
  // Parses a YAML file whose top level is a mapping. Throws ConfigError when
  // the file is missing or is not valid YAML.
  static ConfigReader from_file(const std::string& path);
  // Parses YAML text; `origin` stands for the file name in messages.
  static ConfigReader from_string(const std::string& text, const std::string& origin);

  // Optional key: leaves `value` (the default) alone when the key is absent.
  template <class T>
  void read(const std::string& key, T& value) {
    read_impl<T>(key, value, nullptr, false);
  }
  template <class T>
  void read(const std::string& key, T& value, const Check<T>& check) {
    read_impl(key, value, &check, false);
  }
  // Mandatory key.
  template <class T>
  void require(const std::string& key, T& value) {
    read_impl<T>(key, value, nullptr, true);
  }
  template <class T>
  void require(const std::string& key, T& value, const Check<T>& check) {
    read_impl(key, value, &check, true);
  }

  bool has(const std::string& key) const;
  // A nested mapping. An absent section reads as empty (all defaults).
  ConfigReader section(const std::string& key);

  // A list of mappings (e.g. the obstacles of a scenario): one reader per
  // element, with key paths like "obstacles[2].height_m". Absent: empty.
  std::vector<ConfigReader> list(const std::string& key);

  // Throws ConfigError naming the first key in the whole document that was
  // never read. Call it once on the reader returned by from_file.
  void finish() const;

  // Throws ConfigError for `key` with the given expectation.
  [[noreturn]] void fail(const std::string& key, const std::string& expected) const;

  const std::string& file() const { return file_; }
  // A path from this file made usable: absolute paths stay, relative ones
  // are taken relative to the directory of the config file.
  std::string resolve_path(const std::string& path) const;
  std::string path_of(const std::string& key) const;

 private:
  ConfigReader(YAML::Node node, std::string file, std::string prefix, std::shared_ptr<std::set<std::string>> consumed);

  template <class T>
  void read_impl(const std::string& key, T& value, const Check<T>* check, bool mandatory);
  void check_unknown(const YAML::Node& node, const std::string& prefix) const;
  std::string where(const YAML::Node& node) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> consumed_;
};

// Describes a C++ type in words for error messages ("a number", "true or false").
template <class T>
std::string type_words();

}  // namespace tandem::core
