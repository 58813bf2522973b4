// SPDX-License-Identifier: Apache-2.0
#pragma once
// Location-aware YAML reading: every error names the file, the line and the full key path, and
// keys nobody asked for are reported as unknown (a misspelt key must not be silently ignored).
// A key given twice in one mapping, a key that is not a plain name (`? [a, b]`) and a second
// document are errors at load; CR-LF and CR-only line endings read as LF. Numbers are read against their physical
// range.
//
// Usage:
//   ConfigFile file("config/bench/default.yaml");          // throws ConfigError on bad YAML
//   ConfigNode plant = file.root().Child("plant");
//   double j_w = plant.InRange("J_W_kgm2", {1e-3, 100.0});
//   int cells = static_cast<int>(plant.Integer("cells_series", 1, 10000));  // in [1, 10000]
//   plant.RejectUnknownKeys();                            // after reading every key of the map
//
// ConfigError::what() reads "config/x.yaml:12: plant.J_W_kgm2: must be in [0.001, 100] (got 1e+308)".
//
// Overrides set any key by its dotted path before the file is read (`velbench --set`, the Python
// API, sweep points); an error in an overridden value, or an override of a key nobody reads, names
// the override's source and line instead of the file:
//   ConfigFile file(path, {{.key = "plant.J_W_kgm2", .value = "0.2", .source = "sweep.yaml", .line = 7}});

#include <yaml-cpp/yaml.h>

#include <climits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::io {

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// One key set by its dotted path, in place of (or in addition to) the file's value.
struct ConfigOverride {
  std::string key;                  ///< dotted path into the file's mappings: "plant.J_W_kgm2"
  std::string value;                ///< YAML text of the value: "0.2", "[1, 2]", "PI"
  std::string source = "override";  ///< named in errors instead of the configuration file
  int line = 0;                     ///< line in `source` (0: none)
};
using ConfigOverrides = std::vector<ConfigOverride>;

/// A closed interval [min, max] a value must lie in.
struct Range {
  double min;
  double max;
};

// The implicit move assignment uses YAML::Node's, which is not noexcept; no ConfigNode is moved
// where an exception could not propagate.
// NOLINTNEXTLINE(bugprone-exception-escape)
class ConfigNode {
 public:
  /// Overrides, keyed by their dotted path, for locating errors (ConfigFile sets them).
  using OverrideIndex = std::shared_ptr<const std::map<std::string, ConfigOverride>>;
  ConfigNode(const YAML::Node& node, std::string path, std::shared_ptr<const std::string> file,
             OverrideIndex overrides = nullptr);

  bool Has(const std::string& key) const;
  ConfigNode Child(const std::string& key) const;                         ///< must exist and be a map
  std::optional<ConfigNode> OptionalChild(const std::string& key) const;  ///< a map, or absent
  double Number(const std::string& key) const;                            ///< any finite number
  double NumberOr(const std::string& key, double fallback) const;
  /// A number in `range`; out of it: "must be in [min, max] (got x)" (a wrong sign says so first).
  double InRange(const std::string& key, Range range) const;
  double InRangeOr(const std::string& key, double fallback, Range range) const;
  /// An integer in [min_value, max_value]; the default max keeps a cast to int exact.
  long long Integer(const std::string& key, long long min_value, long long max_value = INT_MAX) const;
  long long IntegerOr(const std::string& key, long long fallback, long long min_value,
                      long long max_value = INT_MAX) const;
  /// A list of `size` numbers, each in `range`.
  std::vector<double> Numbers(const std::string& key, std::size_t size, Range range) const;
  bool BoolOr(const std::string& key, bool fallback) const;
  std::string Text(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string TextOr(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;

  /// A list of at least `min_size` scalars, each as its YAML text ("0.2", "PI").
  std::vector<std::string> Texts(const std::string& key, std::size_t min_size = 1) const;
  /// This map's keys in file order (for maps keyed by the user: a sweep's `grid`); marks none read.
  std::vector<std::string> Keys() const;
  /// Throws for the first key of this map that no accessor has read.
  void RejectUnknownKeys() const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  int line() const;
  int LineOf(const std::string& key) const;           ///< the key's line, else this map's
  std::string KeyPath(const std::string& key) const;  ///< "plant.J_W_kgm2"
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

 private:
  YAML::Node Get(const std::string& key) const;  // marks the key as read
  /// The error for `key`: at the override that set it (or one of its parents), else at `line`.
  ConfigError ErrorAt(const std::string& key, int line, const std::string& message) const;
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::shared_ptr<std::set<std::string>> read_;
  OverrideIndex overrides_;
};

class ConfigFile {
 public:
  /// Reads `path` and applies `overrides` in order; a bad override is a ConfigError at its source.
  explicit ConfigFile(const std::string& path, const ConfigOverrides& overrides = {});
  const ConfigNode& root() const { return root_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  ConfigNode root_;
};

}  // namespace velbench::io
