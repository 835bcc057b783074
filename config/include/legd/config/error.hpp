#pragma once
// The exception every configuration problem is reported with. Not real-time safe.

#include <stdexcept>
#include <string>

namespace legd::config {

/// Bad user input in a configuration file (or the URDF it names). what() reads
///   `<file>:<line>:<column>: <key path>: <reason>`
/// e.g. `config/legd.yaml:42:15: can.joints.LF_KFE.node_id: 200 is out of range [1, 127]`.
/// Line and column are 1-based; they (and the key path) are left out where unknown, e.g.
/// for a file that cannot be opened.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key_path, std::string reason);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }      ///< 1-based; 0 when unknown
  int column() const noexcept { return column_; }  ///< 1-based; 0 when unknown
  const std::string& key_path() const noexcept { return key_path_; }  ///< may be empty
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_path_;
  std::string reason_;
};

}  // namespace legd::config
