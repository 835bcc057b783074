#include "legd/config/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

namespace legd::config {
namespace {

// What a node is, for "expected X, got Y".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (null)";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
  }
  return "an unknown node";
}

// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

bool decode_double(const YAML::Node& node, double& out) {
  return node.IsScalar() && YAML::convert<double>::decode(node, out);
}

}  // namespace

std::string format_number(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("?");
}

std::string child_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string item_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

// ---- Value -----------------------------------------------------------------------------

Value::Value(std::shared_ptr<const std::string> file, YAML::Node node, std::string path)
    : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

int Value::line() const noexcept {
  const YAML::Mark mark = node_.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

int Value::column() const noexcept {
  const YAML::Mark mark = node_.Mark();
  return mark.is_null() ? 0 : mark.column + 1;
}

void Value::fail(std::string_view reason) const {
  throw ConfigError(*file_, line(), column(), path_, std::string(reason));
}

bool Value::as_bool() const {
  bool out = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, out)) {
    fail("expected true or false, got " + describe(node_));
  }
  return out;
}

std::string Value::as_string() const {
  if (!node_.IsScalar()) {
    fail("expected a string, got " + describe(node_));
  }
  if (node_.Scalar().empty()) {
    fail("must not be empty");
  }
  return node_.Scalar();
}

std::string Value::as_choice(std::initializer_list<std::string_view> choices) const {
  std::string text = as_string();
  std::string list;
  for (std::string_view c : choices) {
    if (c == text) {
      return text;
    }
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  fail("'" + text + "' is not one of: " + list);
}

std::int64_t Value::as_int(std::int64_t lo, std::int64_t hi) const {
  long long as_integer = 0;
  double as_real = 0.0;
  std::int64_t v = 0;
  if (node_.IsScalar() && YAML::convert<long long>::decode(node_, as_integer)) {
    v = as_integer;
  } else if (decode_double(node_, as_real) && std::isfinite(as_real) &&
             std::trunc(as_real) == as_real && std::fabs(as_real) < 9.0e18) {
    v = static_cast<std::int64_t>(as_real);  // 1e6 and friends
  } else if (decode_double(node_, as_real)) {
    fail("expected an integer, got " + node_.Scalar());
  } else {
    fail("expected an integer, got " + describe(node_));
  }
  if (v < lo || v > hi) {
    fail(std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  }
  return v;
}

double Value::as_double(double lo, double hi) const {
  double v = 0.0;
  if (!decode_double(node_, v)) {
    fail("expected a number, got " + describe(node_));
  }
  if (!std::isfinite(v)) {
    fail("expected a finite number, got " + node_.Scalar());
  }
  if (v < lo || v > hi) {
    fail(format_number(v) + " is out of range [" + format_number(lo) + ", " +
         format_number(hi) + "]");
  }
  return v;
}

std::size_t Value::list_size() const {
  if (!node_.IsSequence()) {
    fail("expected a list, got " + describe(node_));
  }
  return node_.size();
}

// ---- MapReader -------------------------------------------------------------------------

MapReader::MapReader(const Value& map) : map_(map) {
  if (!map.node().IsMap()) {
    map.fail("expected a map, got " + describe(map.node()));
  }
  for (const auto& kv : map.node()) {
    if (!kv.first.IsScalar()) {
      make(kv.first, map.path()).fail("a key must be a plain name, got " + describe(kv.first));
    }
    const std::string& name = kv.first.Scalar();
    if (const Item* first = find(name)) {
      make(kv.first, child_path(map.path(), name))
          .fail("duplicate key (first at line " +
                std::to_string(make(first->key, "").line()) + ")");
    }
    items_.push_back(Item{name, kv.first, kv.second});
  }
}

MapReader::Item* MapReader::find(std::string_view key) {
  for (Item& item : items_) {
    if (item.name == key) {
      return &item;
    }
  }
  return nullptr;
}

Value MapReader::make(const YAML::Node& node, std::string path) const {
  return Value(map_.file_, node, std::move(path));
}

Value MapReader::value_of(const Item& item) const {
  return make(item.value, child_path(map_.path(), item.name));
}

Value MapReader::required(std::string_view key) {
  requested_.emplace_back(key);
  Item* item = find(key);
  if (item == nullptr) {
    std::string hint;
    for (const Item& other : items_) {
      if (!other.read && edit_distance(other.name, key) <= 2) {
        hint = " (is '" + other.name + "' a misspelling of it?)";
        break;
      }
    }
    map_.fail("missing required key '" + std::string(key) + "'" + hint);
  }
  item->read = true;
  if (item->value.IsNull()) {
    // A null value has no position of its own (yaml-cpp marks the next token): the key's.
    make(item->key, child_path(map_.path(), item->name)).fail("missing value");
  }
  return value_of(*item);
}

std::optional<Value> MapReader::optional(std::string_view key) {
  requested_.emplace_back(key);
  Item* item = find(key);
  if (item == nullptr) {
    return std::nullopt;
  }
  item->read = true;
  if (item->value.IsNull()) {
    return std::nullopt;
  }
  return value_of(*item);
}

std::vector<MapReader::Entry> MapReader::entries() {
  std::vector<Entry> out;
  out.reserve(items_.size());
  for (Item& item : items_) {
    item.read = true;
    const std::string path = child_path(map_.path(), item.name);
    out.push_back(Entry{item.name, make(item.key, path), value_of(item)});
  }
  return out;
}

void MapReader::finish() const {
  for (const Item& item : items_) {
    if (item.read) {
      continue;
    }
    std::string known;
    for (const std::string& k : requested_) {
      known += (known.empty() ? "" : ", ") + k;
    }
    make(item.key, child_path(map_.path(), item.name))
        .fail("unknown key '" + item.name + "'" +
              (known.empty() ? std::string(" (this map takes no keys)")
                             : " (expected one of: " + known + ")"));
  }
}

// ---- parsing ---------------------------------------------------------------------------

Value parse_yaml_string(const std::string& text, std::string name) {
  auto file = std::make_shared<const std::string>(std::move(name));
  try {
    return Value(file, YAML::Load(text), "");
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
    const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
    throw ConfigError(*file, line, column, "", "YAML syntax error: " + e.msg);
  }
}

Value parse_yaml_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw ConfigError(name, 0, 0, "",
                      std::filesystem::exists(file, ec) ? "not a regular file"
                                                        : "no such file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ConfigError(name, 0, 0, "", "cannot open the file");
  }
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) {
    throw ConfigError(name, 0, 0, "", "cannot read the file");
  }
  return parse_yaml_string(text, name);
}

}  // namespace legd::config
