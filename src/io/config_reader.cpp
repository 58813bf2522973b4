// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/config_reader.hpp"

#include "velbench/io/text_fields.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace velbench::io {
namespace {

// An offending value as echoed in messages: quoted and shortened (a 1 MB value is not echoed whole).
std::string ValueText(const YAML::Node& v) { return v.IsScalar() ? Quote(v.Scalar()) : std::string("<not a scalar>"); }

std::string Format(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// CR-LF and CR-only line endings as LF: yaml-cpp reads a CR-only file as one line.
std::string NormaliseLineEndings(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      out += text[i];
    } else if (i + 1 == text.size() || text[i + 1] != '\n') {
      out += '\n';
    }
  }
  return out;
}

// yaml-cpp keeps the first of two equal keys silently and accepts keys that are lists or maps
// (`? [a, b]`), which ConfigNode cannot name: both are errors here, with their lines. Aliases are
// walked as often as they are used, so the walk is bounded in depth (an alias inside itself) and
// in nodes (nested aliases expanding exponentially).
struct KeyChecker {
  static constexpr int kMaxDepth = 64;
  static constexpr long kMaxNodes = 100000;
  const std::string& file;
  long nodes = 0;

  void Check(const YAML::Node& node, const std::string& path, int depth) {
    const std::string where = path.empty() ? "(top level)" : path;
    if (depth > kMaxDepth || ++nodes > kMaxNodes) {
      throw ConfigError(file, std::max(1, node.Mark().line + 1), where.substr(0, where.find_first_of(".[")),
                        depth > kMaxDepth ? "nested deeper than 64 levels (or an alias inside itself)"
                                          : "more than 100000 values (aliases expanding?)");
    }
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) Check(node[i], path + "[" + std::to_string(i) + "]", depth + 1);
      return;
    }
    if (!node.IsMap()) return;
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const int line = (kv.first.Mark().line >= 0 ? kv.first.Mark() : node.Mark()).line + 1;
      if (!kv.first.IsScalar()) {
        throw ConfigError(file, line, where, "a key must be a plain name, not a list, a mapping or empty");
      }
      const std::string key = kv.first.Scalar();
      const std::string key_path = path.empty() ? key : path + "." + key;
      const auto [it, inserted] = first_line.emplace(key, line);
      if (!inserted) {
        throw ConfigError(file, line, key_path,
                          "duplicate key (first given on line " + std::to_string(it->second) + ")");
      }
      Check(kv.second, key_path, depth + 1);
    }
  }
};

// The documents of a file after the first: yaml-cpp's event parser instead of YAML::LoadAll,
// which loops forever, allocating, on a token no document consumes (a lone ',' at the top level:
// yaml-cpp issue #1040, in Debian's 0.7.0; fixed upstream by PR #1319). A document that starts
// where the one before it did is such a token: a syntax error here.
class DocumentScan final : public YAML::EventHandler {
 public:
  /// Throws ConfigError at the first document after the first that is not empty, or at a token
  /// outside every document.
  static void RejectSecondDocument(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentScan scan;
    for (int document = 0; parser.HandleNextDocument(scan); ++document) {
      if (document > 0 && scan.start_.pos == scan.previous_start_) {
        const std::size_t pos = static_cast<std::size_t>(std::max(0, scan.start_.pos));
        throw ConfigError(
            path, scan.start_.line + 1, "",
            "YAML syntax error: unexpected " + Quote(text.substr(pos, 1)) + " outside any mapping or list");
      }
      if (document > 0 && scan.content_) {
        throw ConfigError(path, scan.top_.line + 1, "", "a second YAML document ('---'): one per file");
      }
      scan.previous_start_ = scan.start_.pos;
    }
  }

 private:
  void OnDocumentStart(const YAML::Mark& mark) override {
    start_ = mark;
    depth_ = 0;
    seen_top_ = content_ = false;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { Node(mark, false); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override { Node(mark, true); }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                const std::string& /*value*/) override {
    Node(mark, true);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                       YAML::EmitterStyle::value /*style*/) override {
    Node(mark, true);
    ++depth_;
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t /*anchor*/,
                  YAML::EmitterStyle::value /*style*/) override {
    Node(mark, true);
    ++depth_;
  }
  void OnMapEnd() override { --depth_; }
  void Node(const YAML::Mark& mark, bool content) {
    if (depth_ != 0 || seen_top_) return;
    seen_top_ = true;
    content_ = content;
    top_ = mark;
  }

  YAML::Mark start_, top_;
  int previous_start_ = -1;
  int depth_ = 0;
  bool seen_top_ = false, content_ = false;
};

}  // namespace

ConfigError::ConfigError(const std::string& file, int line, const std::string& key, const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + (key.empty() ? "" : key + ": ") + message),
      file_(file),
      line_(line),
      key_(key) {}

ConfigNode::ConfigNode(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
                       OverrideIndex overrides)
    : node_(node),  // YAML::Node has no move constructor: a copy either way
      path_(std::move(path)),
      file_(std::move(file)),
      read_(std::make_shared<std::set<std::string>>()),
      overrides_(std::move(overrides)) {}

int ConfigNode::line() const { return node_.Mark().line + 1; }

std::string ConfigNode::KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

int ConfigNode::LineOf(const std::string& key) const {
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.as<std::string>() == key) return kv.first.Mark().line + 1;
    }
  }
  return line();
}

ConfigError ConfigNode::ErrorAt(const std::string& key, int line, const std::string& message) const {
  const std::string full = KeyPath(key);
  if (overrides_) {
    for (std::string p = full;;) {  // the key itself, then its parents: `plant: {J_W_kgm2: x}`
      if (const auto it = overrides_->find(p); it != overrides_->end()) {
        return ConfigError(it->second.source, it->second.line, full, message + " (overriding " + *file_ + ")");
      }
      const std::size_t dot = p.rfind('.');
      if (dot == std::string::npos) break;
      p.resize(dot);
    }
    // A mapping an override created on its way (`plantt.J_W_kgm2` makes `plantt`).
    if (const auto it = overrides_->lower_bound(full + ".");
        it != overrides_->end() && it->first.starts_with(full + ".")) {
      return ConfigError(it->second.source, it->second.line, full, message + " (overriding " + *file_ + ")");
    }
  }
  return ConfigError(*file_, line, full, message);
}

void ConfigNode::Fail(const std::string& key, const std::string& message) const {
  throw ErrorAt(key, LineOf(key), message);
}

bool ConfigNode::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node ConfigNode::Get(const std::string& key) const {
  if (!node_.IsMap()) {
    throw ConfigError(*file_, line(), path_.empty() ? "(top level)" : path_, "expected a mapping");
  }
  read_->insert(key);
  const YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) {
    throw ConfigError(*file_, line(), KeyPath(key),
                      "missing key '" + key + "'" + (path_.empty() ? "" : " in '" + path_ + "'"));
  }
  return child;
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  const YAML::Node child = Get(key);
  if (!child.IsMap()) Fail(key, "expected a mapping");
  return ConfigNode(child, KeyPath(key), file_, overrides_);
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) const {
  if (!Has(key)) {
    read_->insert(key);
    return std::nullopt;
  }
  return Child(key);
}

double ConfigNode::Number(const std::string& key) const {
  const YAML::Node v = Get(key);
  double out = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, out) || !std::isfinite(out)) {
    Fail(key, "expected a finite number, got " + ValueText(v));
  }
  return out;
}

double ConfigNode::NumberOr(const std::string& key, double fallback) const {
  if (!Has(key)) {
    read_->insert(key);
    return fallback;
  }
  return Number(key);
}

double ConfigNode::InRange(const std::string& key, Range range) const {
  const double v = Number(key);
  if (v >= range.min && v <= range.max) return v;
  const std::string interval = "[" + Format(range.min) + ", " + Format(range.max) + "]";
  std::string sign;
  if (range.min > 0.0 && v <= 0.0) sign = "must be > 0, ";
  if (range.min == 0.0 && v < 0.0) sign = "must be >= 0, ";
  Fail(key, (sign.empty() ? "must be in " : sign + "in ") + interval + " (got " + Format(v) + ")");
}

double ConfigNode::InRangeOr(const std::string& key, double fallback, Range range) const {
  if (!Has(key)) {
    read_->insert(key);
    return fallback;
  }
  return InRange(key, range);
}

long long ConfigNode::Integer(const std::string& key, long long min_value, long long max_value) const {
  const YAML::Node v = Get(key);
  long long out = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, out)) {
    Fail(key, "expected an integer in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "], got " +
                  ValueText(v));
  }
  if (out < min_value || out > max_value) {
    Fail(key, "must be in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "] (got " +
                  std::to_string(out) + ")");
  }
  return out;
}

long long ConfigNode::IntegerOr(const std::string& key, long long fallback, long long min_value,
                                long long max_value) const {
  if (!Has(key)) {
    read_->insert(key);
    return fallback;
  }
  return Integer(key, min_value, max_value);
}

bool ConfigNode::BoolOr(const std::string& key, bool fallback) const {
  if (!Has(key)) {
    read_->insert(key);
    return fallback;
  }
  const YAML::Node v = Get(key);
  bool out = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, out)) {
    Fail(key, "expected true or false, got " + ValueText(v));
  }
  return out;
}

std::vector<double> ConfigNode::Numbers(const std::string& key, std::size_t size, Range range) const {
  const YAML::Node v = Get(key);
  if (!v.IsSequence() || v.size() != size) {
    Fail(key, "expected a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (const auto& item : v) {
    double x = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, x) || !std::isfinite(x)) {
      Fail(key, "list entry " + ValueText(item) + " is not a finite number");
    }
    if (x < range.min || x > range.max) {
      Fail(key, "list entry " + std::to_string(out.size() + 1) + " must be in [" + Format(range.min) + ", " +
                    Format(range.max) + "] (got " + Format(x) + ")");
    }
    out.push_back(x);
  }
  return out;
}

std::string ConfigNode::Text(const std::string& key, const std::vector<std::string>& allowed) const {
  const YAML::Node v = Get(key);
  if (!v.IsScalar()) Fail(key, "expected a text value");
  std::string s = v.Scalar();
  if (!allowed.empty()) {
    bool ok = false;
    std::string list;
    for (const auto& a : allowed) {
      ok = ok || a == s;
      list += (list.empty() ? "" : ", ") + a;
    }
    if (!ok) Fail(key, Quote(s) + " is not one of: " + list);
  }
  return s;
}

std::string ConfigNode::TextOr(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) const {
  if (!Has(key)) {
    read_->insert(key);
    return fallback;
  }
  return Text(key, allowed);
}

std::vector<std::string> ConfigNode::Texts(const std::string& key, std::size_t min_size) const {
  const YAML::Node v = Get(key);
  if (!v.IsSequence() || v.size() < min_size) {
    Fail(key, "expected a list of at least " + std::to_string(min_size) + " value" + (min_size == 1 ? "" : "s"));
  }
  std::vector<std::string> out;
  for (const auto& item : v) {
    if (!item.IsScalar()) Fail(key, "list entry " + std::to_string(out.size() + 1) + " is not a single value");
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> out;
  if (node_.IsMap()) {
    for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  }
  return out;
}

void ConfigNode::RejectUnknownKeys() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (read_->count(key) == 0) {
      std::string known;
      for (const auto& k : *read_) known += (known.empty() ? "" : ", ") + k;
      throw ErrorAt(key, kv.first.Mark().line + 1,
                    "unknown key" + (known.empty() ? std::string() : " (known here: " + known + ")"));
    }
  }
}

namespace {

// Sets o.key (a dotted path; missing mappings on the way are created) in `root` to o.value.
void ApplyOverride(const YAML::Node& root, const ConfigOverride& o, const std::string& file) {
  const auto fail = [&o](const std::string& key, const std::string& message) {
    throw ConfigError(o.source, o.line, key, message);
  };
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = o.key.find('.', start);
    parts.push_back(o.key.substr(start, dot - start));
    if (parts.back().empty()) fail(o.key, "an override key is a dotted path of names, such as plant.J_W_kgm2");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    fail(o.key, "YAML syntax error in the value " + Quote(o.value) + ": " + e.msg);
  }
  YAML::Node map;
  map.reset(root);  // reset, not =: assigning a Node would overwrite the tree it refers to
  std::string prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix += (i == 0 ? "" : ".") + parts[i];
    YAML::Node next = map[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      map[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(map[parts[i]]);
    } else if (!next.IsMap()) {
      fail(prefix, "is not a mapping in " + file + ": cannot set " + o.key);
    }
    map.reset(next);
  }
  map[parts.back()] = value;
}

}  // namespace

ConfigFile::ConfigFile(const std::string& path, const ConfigOverrides& overrides)
    : path_(path), root_(YAML::Node(), "", std::make_shared<const std::string>(path)) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, 0, "", "cannot open file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    const std::string yaml = NormaliseLineEndings(text);
    DocumentScan::RejectSecondDocument(yaml, path);
    const YAML::Node node = YAML::Load(yaml);  // the first document
    if (!node.IsMap()) throw ConfigError(path, 1, "", "expected a YAML mapping at the top level");
    KeyChecker{path}.Check(node, "", 0);
    auto index = std::make_shared<std::map<std::string, ConfigOverride>>();
    for (const ConfigOverride& o : overrides) {
      ApplyOverride(node, o, path);
      (*index)[o.key] = o;
    }
    root_ = ConfigNode(node, "", std::make_shared<const std::string>(path), std::move(index));
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, e.mark.line + 1, "", "YAML syntax error: " + e.msg);
  }
}

}  // namespace velbench::io
