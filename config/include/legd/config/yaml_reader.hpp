#pragma once
// Typed, checked reading of YAML documents (over yaml-cpp) that keeps the key path of
// every value and, for every map, the set of keys read so far: a key nobody reads is
// reported as unknown, so typos never pass silently. Every failure is a ConfigError
// naming file, line:column, key path and reason.
//
// Usage:
//   Value root = parse_yaml_file(path);
//   root.read_map([&](MapReader& m) {
//     rate = m.required("rate_hz").as_int(1, 10000);
//     if (auto v = m.optional("name")) name = v->as_string();
//   });  // read_map then fails for any key of the map that was not read
//
// Not real-time safe: allocates and throws. Configuration time only.

#include "legd/config/error.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace legd::config {

class MapReader;

/// One node of a YAML document with the name of its file and its key path
/// (`can.joints.LF_KFE.node_id`, `robot.joint_order[3]`; empty for the document root).
class Value {
 public:
  Value(std::shared_ptr<const std::string> file, YAML::Node node, std::string path);

  const std::string& file() const noexcept { return *file_; }
  const std::string& path() const noexcept { return path_; }
  const YAML::Node& node() const noexcept { return node_; }
  /// 1-based line and column of the node in its file; 0 when unknown.
  int line() const noexcept;
  int column() const noexcept;

  /// YAML's booleans (true/false, yes/no, on/off).
  bool as_bool() const;
  /// A non-empty scalar, as written.
  std::string as_string() const;
  /// One of `choices`.
  std::string as_choice(std::initializer_list<std::string_view> choices) const;
  /// An integer in [lo, hi]. Integral values written as floats (1e6) are accepted.
  std::int64_t as_int(std::int64_t lo, std::int64_t hi) const;
  /// A finite number in [lo, hi].
  double as_double(double lo, double hi) const;

  /// Reads a map: calls f(MapReader&), then fails for any key f did not read.
  template <class F>
  void read_map(F&& f) const;
  /// Reads a list: calls f(Value item) for each item, in order (paths `path[i]`).
  template <class F>
  void read_list(F&& f) const;
  /// The number of items of a list (fails unless this is a list).
  std::size_t list_size() const;

  /// Throws ConfigError at this node's position and key path.
  [[noreturn]] void fail(std::string_view reason) const;

 private:
  friend class MapReader;
  std::shared_ptr<const std::string> file_;
  YAML::Node node_;
  std::string path_;
};

/// The keys of one YAML map, each to be read once. Fails on construction unless the
/// value is a map with scalar, unique keys.
class MapReader {
 public:
  explicit MapReader(const Value& map);

  /// The value of `key`; fails (at the map) if the key is absent or its value null.
  Value required(std::string_view key);
  /// The value of `key`, or nullopt if absent or null (`key: ~`, `key:`).
  std::optional<Value> optional(std::string_view key);

  /// A map whose keys are names chosen by the user (joint names, channels): every
  /// entry in document order. Marks them all read.
  struct Entry {
    std::string name;  ///< the key as written
    Value key;         ///< the key node (for errors about the name itself)
    Value value;       ///< path `<map path>.<name>`
  };
  std::vector<Entry> entries();

  /// Fails at the first key that was not read: "unknown key 'x' (expected one of: ...)".
  void finish() const;

  const Value& value() const noexcept { return map_; }
  [[noreturn]] void fail(std::string_view reason) const { map_.fail(reason); }

 private:
  struct Item {
    std::string name;
    YAML::Node key;
    YAML::Node value;
    bool read = false;
  };
  Item* find(std::string_view key);
  Value make(const YAML::Node& node, std::string path) const;
  Value value_of(const Item& item) const;

  Value map_;
  std::vector<Item> items_;
  std::vector<std::string> requested_;  // keys asked for, for the "unknown key" message
};

/// Parses a YAML file. Fails for a missing or unreadable file and for a syntax error
/// (with its position). Messages name the file by the path as given.
Value parse_yaml_file(const std::filesystem::path& file);
/// Parses YAML text; `name` stands for the file name in messages.
Value parse_yaml_string(const std::string& text, std::string name);

/// The shortest text that reads back as `v` (9.42, not 9.4199999999999999), for messages.
std::string format_number(double v);

/// `path` + `.key`, or `key` at the root.
std::string child_path(const std::string& path, std::string_view key);
/// `path` + `[index]`.
std::string item_path(const std::string& path, std::size_t index);

template <class F>
void Value::read_map(F&& f) const {
  MapReader map(*this);
  f(map);
  map.finish();
}

template <class F>
void Value::read_list(F&& f) const {
  const std::size_t n = list_size();
  for (std::size_t i = 0; i < n; ++i) {
    f(Value(file_, node_[i], item_path(path_, i)));
  }
}

}  // namespace legd::config
