#include "fbsched/io/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

namespace fbsched::io {
namespace {

enum class Kind { kMap, kList, kNumber, kFlag, kText, kNull };

bool parse_number(const std::string& s, double* out) {
  if (s.empty()) return false;
  if (s == ".inf" || s == "+.inf") {
    *out = INFINITY;
    return true;
  }
  if (s == "-.inf") {
    *out = -INFINITY;
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_flag(const std::string& s, bool* out) {
  if (s == "true" || s == "True" || s == "yes" || s == "on") {
    *out = true;
    return true;
  }
  if (s == "false" || s == "False" || s == "no" || s == "off") {
    *out = false;
    return true;
  }
  return false;
}

// A quoted scalar ("32", '1.5') is text, whatever it spells: strict YAML (issue 13) does not turn a string
// into a number. yaml-cpp tags non-plain scalars "!".
bool quoted(const YAML::Node& n) {
  return n.IsScalar() && n.Tag() == "!";
}

bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + extra > s.size() - 1) return false;
    for (int k = 1; k <= extra; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    i += 1 + extra;
  }
  return true;
}

Kind kind_of(const YAML::Node& n) {
  if (n.IsMap()) return Kind::kMap;
  if (n.IsSequence()) return Kind::kList;
  if (!n.IsDefined() || n.IsNull()) return Kind::kNull;
  const std::string s = n.Scalar();
  if (quoted(n)) return Kind::kText;
  double d;
  bool b;
  if (parse_flag(s, &b)) return Kind::kFlag;
  if (parse_number(s, &d)) return Kind::kNumber;
  return Kind::kText;
}

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::kMap:
      return "a mapping";
    case Kind::kList:
      return "a list";
    case Kind::kNumber:
      return "a number";
    case Kind::kFlag:
      return "true or false";
    case Kind::kText:
      return "text";
    case Kind::kNull:
      return "empty";
  }
  return "?";
}

std::string where(const std::string& source, const YAML::Node& n) {
  return fmt::format("{}:{}", source, n.Mark().line + 1);
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

void record_origins(const YAML::Node& n, const std::string& path, const std::string& source,
                    std::map<std::string, std::string>& origins) {
  origins[path] = where(source, n);
  if (n.IsMap()) {
    for (const auto& kv : n)
      record_origins(kv.second, join_path(path, kv.first.as<std::string>()), source, origins);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      record_origins(n[i], fmt::format("{}[{}]", path, i), source, origins);
  }
}

// Strict YAML over the whole user tree: no duplicate keys (yaml-cpp keeps both and the lookup would take
// one in silence), keys are plain text, every text is UTF-8.
void check_strict(const YAML::Node& n, const std::string& path, const std::string& source) {
  if (n.IsScalar() && !valid_utf8(n.Scalar()))
    throw Error(fmt::format("config key '{}' ({}): not valid UTF-8 text", path, where(source, n)));
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw Error(fmt::format("config key under '{}' ({}): a key must be plain text", path,
                                where(source, kv.first)));
      const std::string key = kv.first.Scalar();
      const std::string sub = join_path(path, key);
      if (!valid_utf8(key))
        throw Error(
            fmt::format("config key under '{}' ({}): not valid UTF-8 text", path, where(source, kv.first)));
      if (!seen.insert(key).second)
        throw Error(fmt::format("config key '{}' ({}): given twice", sub, where(source, kv.first)));
      check_strict(kv.second, sub, source);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) check_strict(n[i], fmt::format("{}[{}]", path, i), source);
  }
}

// Checks user against the schema given by the default node def, and returns the merged node.
// origins records "file:line" for every path the user set.
YAML::Node merge_node(const YAML::Node& def, const YAML::Node& user, const std::string& path,
                      const std::string& source, std::map<std::string, std::string>& origins) {
  origins[path] = where(source, user);
  const Kind want = kind_of(def);
  const Kind got = kind_of(user);
  auto mismatch = [&]() {
    throw Error(fmt::format("config key '{}' ({}): expected {}, got {}", path, where(source, user),
                            kind_name(want), kind_name(got)));
  };
  switch (want) {
    case Kind::kMap: {
      if (got != Kind::kMap) mismatch();
      YAML::Node merged = YAML::Clone(def);
      for (const auto& kv : user) {
        const std::string key = kv.first.as<std::string>();
        const std::string sub = join_path(path, key);
        if (!def[key]) {
          throw Error(fmt::format("unknown config key '{}' ({})", sub, where(source, kv.first)));
        }
        merged[key] = merge_node(def[key], kv.second, sub, source, origins);
      }
      return merged;
    }
    case Kind::kList: {
      if (got != Kind::kList) mismatch();
      if (def.size() == 0) {  // no element schema: checked when read
        record_origins(user, path, source, origins);
        return YAML::Clone(user);
      }
      const YAML::Node schema = def[0];
      YAML::Node merged(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < user.size(); ++i) {
        const std::string sub = fmt::format("{}[{}]", path, i);
        const YAML::Node element = user[i];
        if (schema.IsMap() && element.IsMap()) {
          for (const auto& kv : schema) {
            const std::string key = kv.first.as<std::string>();
            // A key whose schema value is null (~) is optional; its reader gives the default.
            if (!element[key] && !kv.second.IsNull()) {
              throw Error(fmt::format("config key '{}.{}' ({}): missing", sub, key, where(source, element)));
            }
          }
        }
        YAML::Node m = merge_node(schema, element, sub, source, origins);
        // An optional key left out stays out (not a null copied from the schema): the element reads as given.
        if (schema.IsMap() && element.IsMap())
          for (const auto& kv : schema)
            if (kv.second.IsNull() && !element[kv.first.as<std::string>()])
              m.remove(kv.first.as<std::string>());
        merged.push_back(m);
      }
      return merged;
    }
    case Kind::kNumber:
      // A list of numbers where the default is one number passes here: some keys take either (a ToO
      // step's visits: one for every band or one per band); a key that takes one refuses the list when read.
      if (got == Kind::kList && std::all_of(user.begin(), user.end(), [](const YAML::Node& x) {
            return kind_of(x) == Kind::kNumber;
          })) {
        record_origins(user, path, source, origins);
        return YAML::Clone(user);
      }
      if (got != want) mismatch();
      return YAML::Clone(user);
    case Kind::kFlag:
      if (got != want) mismatch();
      return YAML::Clone(user);
    case Kind::kText:
      if (got == Kind::kMap || got == Kind::kList) mismatch();
      return YAML::Clone(user);
    case Kind::kNull:
      return YAML::Clone(user);
  }
  return user;
}

void flatten_into(const YAML::Node& n, const std::string& path,
                  std::vector<std::pair<std::string, std::string>>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten_into(kv.second, join_path(path, kv.first.as<std::string>()), out);
  } else if (n.IsSequence()) {
    // One line per list, whatever style the source used.
    YAML::Node copy = YAML::Clone(n);
    std::function<void(YAML::Node)> flow = [&](YAML::Node x) {
      if (x.IsMap() || x.IsSequence()) {
        x.SetStyle(YAML::EmitterStyle::Flow);
        for (auto it = x.begin(); it != x.end(); ++it) flow(x.IsMap() ? it->second : *it);
      }
    };
    flow(copy);
    YAML::Emitter e;
    e << copy;
    out.emplace_back(path, e.c_str());
  } else {
    out.emplace_back(path, n.IsNull() ? "" : n.Scalar());
  }
}

// YAML aliases share nodes, so a few hundred bytes of nested anchors expand into billions of nodes that every
// walk over the tree visits (issue 23: a 377-byte file hung every loader). The tree as walked, aliases
// expanded, is bounded in nodes and depth before anything else reads it; the walk stops at the bound.
constexpr long kMaxConfigNodes = 200000;
constexpr int kMaxConfigDepth = 64;

void check_size(const YAML::Node& n, int depth, long& budget, const std::string& source) {
  if (--budget < 0)
    throw Error(fmt::format("config file {}: more than {} values once aliases are expanded (an alias bomb?)",
                            source, kMaxConfigNodes));
  if (depth > kMaxConfigDepth)
    throw Error(fmt::format("config file {}: nested deeper than {} levels", source, kMaxConfigDepth));
  if (n.IsMap()) {
    for (const auto& kv : n) {
      check_size(kv.first, depth + 1, budget, source);
      check_size(kv.second, depth + 1, budget, source);
    }
  } else if (n.IsSequence()) {
    for (const auto& x : n) check_size(x, depth + 1, budget, source);
  }
}

}  // namespace

Config::Config() {
  try {
    tree_ = YAML::Load(std::string(default_config_text()));
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("built-in default configuration is not valid YAML: {}", e.what()));
  }
}

Config Config::from_text(const std::string& text, const std::string& source) {
  Config c;
  c.merge_text(text, source);
  return c;
}

void Config::merge_text(const std::string& text, const std::string& source) {
  YAML::Node user;
  try {
    user = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("config file {}:{}: invalid YAML: {}", source, e.mark.line + 1, e.msg));
  }
  if (user.IsNull()) return;  // an empty file overrides nothing
  long budget = kMaxConfigNodes;
  check_size(user, 0, budget, source);
  merge(user, source);
}

Config Config::from_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw Error(fmt::format("config file '{}' not found", path));
  // A configuration is a few kilobytes; a bound keeps a wrong file (a database, a log) from being parsed.
  if (std::filesystem::file_size(path) > 16u << 20)
    throw Error(fmt::format("config file '{}' is over 16 MB: not a configuration", path));
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in.good() && !in.eof()) throw Error(fmt::format("config file '{}' cannot be read", path));
  Config c = from_text(ss.str(), path);
  // A file the configuration names by a relative path is found beside the configuration (config/ztf.yaml
  // names config/ztf_fields.csv as ztf_fields.csv), wherever the tool runs; the absolute path is what the
  // run then records, so a resume or a report finds it too.
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  for (const auto& [section, key] :
       std::vector<std::pair<std::string, std::string>>{{"sky_grid", "fields_csv"},
                                                        {"footprint", "map"},
                                                        {"seeing", "csv"},
                                                        {"clouds", "csv"},
                                                        {"too", "events"}}) {
    if (c.origin(section + "." + key).empty()) continue;
    YAML::Node node = c.tree_[section][key];
    if (!node.IsScalar()) continue;
    const std::string value = node.as<std::string>();
    if (value.empty() || std::filesystem::path(value).is_absolute()) continue;
    node = (dir / value).lexically_normal().string();
  }
  return c;
}

void Config::add_band_schemas(const YAML::Node& user) {
  // A band the telescope names (band_names) that is not one of the LSST's six has no default: its entry under
  // bands takes every key, none set, and is read as given (io::bands_from says what it needs).
  const YAML::Node names = user["band_names"] ? user["band_names"] : tree_["band_names"];
  if (!names.IsSequence()) return;  // refused as the wrong kind by the merge
  YAML::Node bands = tree_["bands"];
  for (const auto& n : names) {
    const YAML::Node& known = bands;
    if (!n.IsScalar() || known[n.Scalar()]) continue;
    YAML::Node entry(YAML::NodeType::Map);
    for (const auto& kv : known["g"]) entry[kv.first.as<std::string>()] = YAML::Node(YAML::NodeType::Null);
    bands[n.Scalar()] = entry;
  }
}

void Config::merge(const YAML::Node& user, const std::string& source) {
  if (!user.IsMap()) throw Error(fmt::format("config file {}: the top level must be a mapping", source));
  check_strict(user, "", source);
  add_band_schemas(user);
  tree_ = merge_node(tree_, user, "", source, origin_);
  origin_.erase("");
}

ConfigView Config::root() const {
  return ConfigView(this, tree_, "");
}
ConfigView Config::operator[](const std::string& key) const {
  return root()[key];
}

std::string Config::dump() const {
  if (origin_.empty()) return std::string(default_config_text());
  YAML::Emitter e;
  e << tree_;
  return std::string(e.c_str()) + "\n";
}

std::vector<std::pair<std::string, std::string>> Config::flatten() const {
  std::vector<std::pair<std::string, std::string>> out;
  flatten_into(tree_, "", out);
  return out;
}

namespace {
// The node at a key path of a tree ("a.b[2].c"); an invalid node where there is none.
// Read-only: the walk rebinds a handle (reset) and indexes through const references, so it neither copies
// the tree nor adds the keys it looks up.
YAML::Node node_at(const YAML::Node& root, const std::string& path) {
  YAML::Node n;
  n.reset(root);
  std::size_t pos = 0;
  while (pos < path.size()) {
    std::size_t end = path.find_first_of(".[", pos);
    if (end == std::string::npos) end = path.size();
    const YAML::Node& cur = n;
    if (end > pos) {
      const std::string key = path.substr(pos, end - pos);
      if (!cur.IsMap() || !cur[key]) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(cur[key]);
    }
    pos = end;
    if (pos < path.size() && path[pos] == '[') {
      const std::size_t close = path.find(']', pos);
      if (close == std::string::npos) return YAML::Node(YAML::NodeType::Undefined);
      const std::size_t i = std::stoul(path.substr(pos + 1, close - pos - 1));
      if (!cur.IsSequence() || i >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(cur[i]);
      pos = close + 1;
    }
    if (pos < path.size() && path[pos] == '.') ++pos;
  }
  return n;
}

std::string emitted(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}
}  // namespace

bool Config::is_builtin(const std::string& path) const {
  if (origin(path).empty()) return true;
  static const Config defaults;
  const YAML::Node mine = node_at(tree_, path), builtin = node_at(defaults.tree_, path);
  return mine.IsDefined() && builtin.IsDefined() && emitted(mine) == emitted(builtin);
}

std::string Config::origin(const std::string& path) const {
  auto it = origin_.find(path);
  return it == origin_.end() ? std::string() : it->second;
}

// ---------------------------------------------------------------------------------------------------------
std::string ConfigView::child_path(const std::string& key) const {
  return join_path(path_, key);
}

void ConfigView::fail(const std::string& key, const std::string& message) const {
  const std::string p = key.empty() ? path_ : child_path(key);
  const std::string at = config_ ? config_->origin(p) : std::string();
  if (at.empty()) throw Error(fmt::format("config key '{}': {}", p, message));
  throw Error(fmt::format("config key '{}' ({}): {}", p, at, message));
}

YAML::Node ConfigView::child(const std::string& key) const {
  if (!node_.IsMap() || !node_[key]) fail(key, "missing");
  return node_[key];
}

bool ConfigView::has(const std::string& key) const {
  return node_.IsMap() && node_[key];
}

bool ConfigView::given(const std::string& key) const {
  return has(key) && !node_[key].IsNull();
}

bool ConfigView::is_list(const std::string& key) const {
  return has(key) && node_[key].IsSequence();
}

ConfigView ConfigView::operator[](const std::string& key) const {
  YAML::Node n = child(key);
  if (!n.IsMap()) fail(key, "expected a mapping");
  return ConfigView(config_, n, child_path(key));
}

std::vector<std::string> ConfigView::keys() const {
  std::vector<std::string> out;
  if (node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

double ConfigView::number(const std::string& key) const {
  const YAML::Node n = child(key);
  double v;
  if (!n.IsScalar() || quoted(n) || !parse_number(n.Scalar(), &v)) fail(key, "expected a number");
  if (std::isnan(v)) fail(key, "is not a number");
  return v;
}

double ConfigView::number(const std::string& key, double lo, double hi) const {
  const double v = number(key);
  if (!(v >= lo && v <= hi)) fail(key, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
  return v;
}

int ConfigView::integer(const std::string& key, int lo, int hi) const {
  const double v = number(key, lo, hi);
  if (v != std::floor(v)) fail(key, fmt::format("{} is not an integer", v));
  return static_cast<int>(v);
}

bool ConfigView::flag(const std::string& key) const {
  const YAML::Node n = child(key);
  bool b;
  if (!n.IsScalar() || quoted(n) || !parse_flag(n.Scalar(), &b)) fail(key, "expected true or false");
  return b;
}

std::string ConfigView::text(const std::string& key) const {
  const YAML::Node n = child(key);
  if (n.IsNull()) return "";
  if (!n.IsScalar()) fail(key, "expected text");
  return n.Scalar();
}

std::string ConfigView::choice(const std::string& key, const std::vector<std::string>& choices) const {
  const std::string v = text(key);
  for (const auto& c : choices)
    if (c == v) return v;
  fail(key, fmt::format("'{}' is not one of: {}", v, fmt::join(choices, ", ")));
}

std::vector<double> ConfigView::numbers(const std::string& key, std::size_t count) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence()) fail(key, "expected a list of numbers");
  if (count != 0 && n.size() != count) fail(key, fmt::format("expected {} numbers, got {}", count, n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v;
    if (!n[i].IsScalar() || quoted(n[i]) || !parse_number(n[i].Scalar(), &v))
      fail(key, fmt::format("item {} is not a number", i));
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> ConfigView::texts(const std::string& key) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence()) fail(key, "expected a list of text values");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) fail(key, fmt::format("item {} is not a text value", i));
    out.push_back(n[i].Scalar());
  }
  return out;
}

std::vector<ConfigView> ConfigView::items(const std::string& key,
                                          const std::vector<std::string>& allowed) const {
  const YAML::Node n = child(key);
  if (!n.IsSequence()) fail(key, "expected a list");
  std::vector<ConfigView> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsMap()) fail(key, fmt::format("item {} is not a mapping", i));
    if (!allowed.empty())
      for (const auto& kv : n[i]) {
        const std::string k = kv.first.as<std::string>();
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
          fail(key, fmt::format("item {}: unknown key '{}' (expected {})", i, k, fmt::join(allowed, ", ")));
      }
    out.emplace_back(config_, n[i], fmt::format("{}[{}]", child_path(key), i));
  }
  return out;
}

}  // namespace fbsched::io
