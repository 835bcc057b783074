// legd::config's YAML reader: typed reads, key paths, positions and unknown keys.

#include "legd/config/yaml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using legd::config::ConfigError;
using legd::config::MapReader;
using legd::config::parse_yaml_string;
using legd::config::Value;
using ::testing::HasSubstr;

// Runs f on the document's root and returns the ConfigError's message ("" if none).
template <class F>
std::string error_of(const std::string& yaml, F&& f) {
  try {
    f(parse_yaml_string(yaml, "doc.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlReader, ReadsTypedValues) {
  const Value root = parse_yaml_string("a: 3\nb: 2.5\nc: yes\nd: text\ne: 1e6\nl: [1, 2]\n", "doc.yaml");
  root.read_map([](MapReader& m) {
    EXPECT_EQ(m.required("a").as_int(0, 10), 3);
    EXPECT_DOUBLE_EQ(m.required("b").as_double(0, 10), 2.5);
    EXPECT_TRUE(m.required("c").as_bool());
    EXPECT_EQ(m.required("d").as_string(), "text");
    EXPECT_EQ(m.required("e").as_int(0, 2'000'000), 1'000'000);
    std::vector<std::int64_t> l;
    m.required("l").read_list([&](const Value& v) { l.push_back(v.as_int(0, 9)); });
    EXPECT_EQ(l, (std::vector<std::int64_t>{1, 2}));
    EXPECT_FALSE(m.optional("absent"));
  });
}

TEST(YamlReader, OutOfRangeNamesPositionPathAndRange) {
  const std::string msg = error_of("outer:\n  inner: {id: 200}\n", [](const Value& root) {
    root.read_map([](MapReader& m) {
      m.required("outer").read_map([](MapReader& o) {
        o.required("inner").read_map([](MapReader& i) { i.required("id").as_int(1, 127); });
      });
    });
  });
  EXPECT_EQ(msg, "doc.yaml:2:15: outer.inner.id: 200 is out of range [1, 127]");
}

TEST(YamlReader, UnknownKeyIsAnErrorAtTheKey) {
  const std::string msg = error_of("a: 1\nbb: 2\n", [](const Value& root) {
    root.read_map([](MapReader& m) { m.required("a").as_int(0, 9); });
  });
  EXPECT_EQ(msg, "doc.yaml:2:1: bb: unknown key 'bb' (expected one of: a)");
}

TEST(YamlReader, DuplicateKeyIsAnError) {
  const std::string msg = error_of("a: 1\na: 2\n", [](const Value& root) {
    root.read_map([](MapReader& m) { m.required("a").as_int(0, 9); });
  });
  EXPECT_THAT(msg, HasSubstr("doc.yaml:2:1: a: duplicate key (first at line 1)"));
}

TEST(YamlReader, WrongTypesSayWhatWasExpectedAndFound) {
  auto read = [](const std::string& yaml, auto f) {
    return error_of(yaml, [&](const Value& root) { root.read_map([&](MapReader& m) { f(m.required("k")); }); });
  };
  EXPECT_THAT(read("k: abc", [](const Value& v) { v.as_double(0, 1); }),
              HasSubstr("k: expected a number, got 'abc'"));
  EXPECT_THAT(read("k: 1.5", [](const Value& v) { v.as_int(0, 9); }),
              HasSubstr("k: expected an integer, got 1.5"));
  EXPECT_THAT(read("k: {x: 1}", [](const Value& v) { v.as_int(0, 9); }),
              HasSubstr("k: expected an integer, got a map"));
  EXPECT_THAT(read("k: 3", [](const Value& v) { v.read_map([](MapReader&) {}); }),
              HasSubstr("k: expected a map, got '3'"));
  EXPECT_THAT(read("k: [1]", [](const Value& v) { v.as_bool(); }),
              HasSubstr("k: expected true or false, got a list"));
  EXPECT_THAT(read("k: .nan", [](const Value& v) { v.as_double(0, 1); }),
              HasSubstr("k: expected a finite number"));
  EXPECT_THAT(read("k: loud", [](const Value& v) { v.as_choice({"info", "warn"}); }),
              HasSubstr("k: 'loud' is not one of: info, warn"));
  EXPECT_THAT(read("k:", [](const Value& v) { v.as_int(0, 1); }), HasSubstr("k: missing value"));
}

TEST(YamlReader, MissingKeyIsReportedAtItsMap) {
  const std::string msg = error_of("m:\n  a: 1\n", [](const Value& root) {
    root.read_map([](MapReader& m) {
      m.required("m").read_map([](MapReader& i) {
        i.required("a").as_int(0, 9);
        i.required("b").as_int(0, 9);
      });
    });
  });
  EXPECT_EQ(msg, "doc.yaml:2:3: m: missing required key 'b'");
}

TEST(YamlReader, ListItemsHaveIndexedPaths) {
  const std::string msg = error_of("l: [1, 2, x]\n", [](const Value& root) {
    root.read_map([](MapReader& m) {
      m.required("l").read_list([](const Value& v) { v.as_int(0, 9); });
    });
  });
  EXPECT_EQ(msg, "doc.yaml:1:11: l[2]: expected an integer, got 'x'");
}

TEST(YamlReader, SyntaxErrorHasItsPosition) {
  try {
    parse_yaml_string("a: [1, 2\nb: 3\n", "doc.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("doc.yaml:"));
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
    EXPECT_GT(e.line(), 0);
  }
}

TEST(YamlReader, MissingFileIsAnError) {
  try {
    legd::config::parse_yaml_file("/nonexistent/legd.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/legd.yaml: no such file");
  }
}

}  // namespace
