#pragma once
// The YAML configuration: compiled-in defaults (config/defaults.yaml) overridden by any subset from a file.
// Every key of an override must exist in the defaults and have the same kind (mapping, list, number, flag,
// text); errors name the key path and the file line. Typed access goes through ConfigView, whose range
// checks name the key and, when the value came from a file, its line.
#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fbsched/util/error.hpp"

namespace fbsched::io {

std::string_view default_config_text();

class ConfigView;

class Config {
 public:
  // The built-in defaults.
  Config();
  // Defaults overridden by the YAML file at path (throws Error on a missing file, bad YAML, unknown key...).
  static Config from_file(const std::string& path);
  // Defaults overridden by YAML text; source names it in messages.
  static Config from_text(const std::string& text, const std::string& source);
  // Merges YAML text over this configuration, with the same checks as a file (source names it in errors).
  void merge_text(const std::string& text, const std::string& source);

  ConfigView root() const;
  ConfigView operator[](const std::string& key) const;

  // The effective configuration as YAML (the commented defaults verbatim when nothing was overridden).
  std::string dump() const;
  // Flattened key=value pairs of the effective configuration, for the output database's info table.
  std::vector<std::pair<std::string, std::string>> flatten() const;
  // Where a key path was set: "file:line", or empty for a built-in default.
  std::string origin(const std::string& path) const;
  bool overridden() const { return !origin_.empty(); }
  // The value at a key path ("deep_drilling.sequence[0].band") is the built-in default's: unset, or set to
  // the same (as a recorded configuration sets every key).
  bool is_builtin(const std::string& path) const;

 private:
  void merge(const YAML::Node& user, const std::string& source);
  void add_band_schemas(const YAML::Node& user);
  YAML::Node tree_;
  std::map<std::string, std::string> origin_;
};

// A typed, checked view of one mapping (or list element) of a Config.
class ConfigView {
 public:
  ConfigView(const Config* config, YAML::Node node, std::string path)
      : config_(config), node_(std::move(node)), path_(std::move(path)) {}

  ConfigView operator[](const std::string& key) const;
  bool has(const std::string& key) const;
  // Present with a value (an optional key whose schema value is null may be absent or null: not given).
  bool given(const std::string& key) const;
  bool is_list(const std::string& key) const;  // given, as a list
  // An optional number: fallback when not given, else a number in [lo, hi].
  double number_or(const std::string& key, double lo, double hi, double fallback) const {
    return given(key) ? number(key, lo, hi) : fallback;
  }
  const std::string& path() const { return path_; }
  const Config& config() const { return *config_; }

  double number(const std::string& key) const;
  // A number in [lo, hi]; out of range is an error naming the key and the range.
  double number(const std::string& key, double lo, double hi) const;
  int integer(const std::string& key, int lo, int hi) const;
  bool flag(const std::string& key) const;
  std::string text(const std::string& key) const;
  // A text value that must be one of choices.
  std::string choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::vector<double> numbers(const std::string& key, std::size_t count) const;
  // A list of text values (e.g. band names).
  std::vector<std::string> texts(const std::string& key) const;
  // The list's mappings; with allowed, a key outside it is an error (lists with no default element).
  std::vector<ConfigView> items(const std::string& key, const std::vector<std::string>& allowed = {}) const;
  std::vector<std::string> keys() const;

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  std::string child_path(const std::string& key) const;
  YAML::Node child(const std::string& key) const;
  const Config* config_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace fbsched::io
