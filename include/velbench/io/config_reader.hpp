#pragma once
// Location-aware YAML reading: every error names the file, the line and the full key path, and
// keys nobody asked for are reported as unknown (a misspelt key must not be silently ignored).
//
// Usage:
//   ConfigFile file("config/bench/default.yaml");          // throws ConfigError on bad YAML
//   ConfigNode plant = file.root().Child("plant");
//   double j_w = plant.Positive("J_W_kgm2");
//   plant.RejectUnknownKeys();                            // after reading every key of the map
//
// ConfigError::what() reads "config/x.yaml:12: plant.J_W_kgm2: must be > 0 (got -0.1)".

#include <yaml-cpp/yaml.h>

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

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path, std::shared_ptr<const std::string> file);

  bool Has(const std::string& key) const;
  ConfigNode Child(const std::string& key) const;  ///< must exist and be a map
  std::optional<ConfigNode> OptionalChild(const std::string& key) const;  ///< a map, or absent
  double Number(const std::string& key) const;
  double NumberOr(const std::string& key, double fallback) const;
  double Positive(const std::string& key) const;      ///< > 0
  double NonNegative(const std::string& key) const;   ///< >= 0
  double PositiveOr(const std::string& key, double fallback) const;
  double NonNegativeOr(const std::string& key, double fallback) const;
  long long Integer(const std::string& key, long long min_value) const;
  long long IntegerOr(const std::string& key, long long fallback, long long min_value) const;
  std::vector<double> Numbers(const std::string& key, std::size_t size) const;
  bool BoolOr(const std::string& key, bool fallback) const;
  std::string Text(const std::string& key, const std::vector<std::string>& allowed) const;
  std::string TextOr(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) const;

  /// Throws for the first key of this map that no accessor has read.
  void RejectUnknownKeys() const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  int line() const;
  const std::string& path() const { return path_; }

 private:
  YAML::Node Get(const std::string& key) const;  // marks the key as read
  std::string KeyPath(const std::string& key) const;
  int LineOf(const std::string& key) const;
  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const std::string> file_;
  std::shared_ptr<std::set<std::string>> read_;
};

class ConfigFile {
 public:
  explicit ConfigFile(const std::string& path);
  const ConfigNode& root() const { return root_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  ConfigNode root_;
};

}  // namespace velbench::io
