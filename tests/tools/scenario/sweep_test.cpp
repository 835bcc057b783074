// Sweep files: the grid's cases (every combination, first axis slowest), the values put
// into the file at their key paths, short axes, several keys per axis, ranges, and the
// errors of a bad key path or a misspelt sweep key.

#include "sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "legd/config/error.hpp"

namespace legd::scenario {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("legd_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

const std::string kBase =
    "name: grid\n"
    "duration: 60\n"
    "short_duration: 10\n"
    "commands:\n"
    "  - {t: 0, mode: stand}\n"
    "  - {t: 1, mode: walk, vx: 0.1}\n"
    "disturbances:\n"
    "  - {at: {foot: LH, event: lift_off, nth: 2}, delay: 0, type: push, force: [0, 0, 0], duration: 0.3}\n"
    "metrics: [{name: fall, kind: fall}]\n";

std::string error_of(const std::string& sweep) {
  try {
    load_sweep(write("bad.yaml", kBase + sweep), "/src", false);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Sweep, EveryCombinationWithTheValuesInPlace) {
  const fs::path file = write(
      "grid.yaml", kBase +
                       "sweep:\n"
                       "  grid:\n"
                       "    - {name: vx, set: 'commands[1].vx', values: [-0.15, 0.05, 0.25], short_values: [0.25]}\n"
                       "    - {name: vy, set: 'commands[1].vy', values: [-0.1, 0.1]}\n"
                       "    - name: push\n"
                       "      set: ['disturbances[0].force', 'disturbances[0].duration']\n"
                       "      values: [[[60, 0, 0], 0.3], [[0, 40, 0], 1.0]]\n"
                       "      labels: [+x60, +y40]\n"
                       "    - {name: start, set: 'disturbances[0].delay', range: {from: 0, step: 0.7, count: 4}}\n"
                       "  min_pass_rate: 95\n"
                       "  case_csv: failing\n");
  const auto sweep = load_sweep(file, "/src", false);
  ASSERT_TRUE(sweep);
  EXPECT_EQ(sweep->name, "grid");
  EXPECT_EQ(sweep->spec.min_pass_rate, 95.0);
  EXPECT_EQ(sweep->spec.case_csv, "failing");
  ASSERT_EQ(sweep->cases.size(), 3u * 2u * 2u * 4u);
  const Case& first = sweep->cases.front();
  EXPECT_EQ(first.index, 1);
  EXPECT_EQ(first.label, "vx=-0.15 vy=-0.1 push=+x60 start=0");
  EXPECT_EQ(first.scenario.commands[1].vx, -0.15);
  EXPECT_EQ(first.scenario.commands[1].vy, -0.1);
  EXPECT_EQ(first.scenario.pushes[0].force, Eigen::Vector3d(60, 0, 0));
  EXPECT_EQ(first.scenario.pushes[0].duration, 0.3);
  const Case& c = sweep->cases[1 * 16 + 1 * 8 + 1 * 4 + 3];  // vx 0.05, vy 0.1, +y40, start 2.1
  EXPECT_EQ(c.label, "vx=0.05 vy=0.1 push=+y40 start=2.1");
  EXPECT_EQ(c.values, (std::vector<std::string>{"0.05", "0.1", "+y40", "2.1"}));
  EXPECT_EQ(c.scenario.commands[1].vx, 0.05);
  EXPECT_EQ(c.scenario.pushes[0].force, Eigen::Vector3d(0, 40, 0));
  EXPECT_EQ(c.scenario.pushes[0].duration, 1.0);
  EXPECT_NEAR(c.scenario.pushes[0].at.delay, 2.1, 1e-12);
  EXPECT_EQ(c.scenario.pushes[0].at.nth, 2);  // untouched keys stay
  EXPECT_EQ(c.scenario.duration, 60.0);
  // --short: the short values where an axis has them.
  const auto short_sweep = load_sweep(file, "/src", true);
  ASSERT_EQ(short_sweep->cases.size(), 1u * 2u * 2u * 4u);
  EXPECT_EQ(short_sweep->cases[0].scenario.commands[1].vx, 0.25);
  // A file without a sweep section.
  EXPECT_FALSE(load_sweep(write("plain.yaml", kBase), "/src", false));
}

TEST(Sweep, BadKeysAndPathsAreErrorsWithTheirPlace) {
  EXPECT_THAT(error_of("sweep:\n  gird: []\n"),
              HasSubstr(":11:3: sweep: missing required key 'grid' (is 'gird' a misspelling"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: vx, set: 'commands[1].vx', valeus: [1]}\n"),
              HasSubstr(":12:41: sweep.grid[0].valeus: unknown key 'valeus'"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: vx, set: 'commands[5].vx', values: [1]}\n"),
              HasSubstr(":12:23: sweep.grid[0].set: 'commands[5].vx': commands has 2 items, no [5]"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: vx, set: 'comands[1].vx', values: [1]}\n"),
              HasSubstr("'comands[1].vx': the file has no key 'comands'"));
  // A new last key goes in and the scenario loader names it.
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: vx, set: 'commands[1].vxx', values: [1]}\n"),
              HasSubstr("commands[1].vxx: unknown key 'vxx'"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: vx, set: 'commands[1]..vx', values: [1]}\n"),
              HasSubstr("is not a key path"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: p, set: [a, b], values: [1]}\n"),
              HasSubstr("this axis sets 2 keys: each value is a list of as many"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: v, set: seed, values: [1, 2], labels: [a]}\n"),
              HasSubstr("needs one label per value (2)"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: v, set: seed, values: [1]}\n  figure: [e_w]\n"),
              HasSubstr("'e_w' is not a CSV column"));
  // A value the scenario loader refuses, at the value's own line.
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: v, set: 'commands[1].vx', values: [fast]}\n"),
              HasSubstr(":12:49: commands[1].vx: expected a number, got 'fast'"));
}

// A grid too large to read is an error at the axis that makes it so (found writing the fuzz target of the
// loader: ranges of count 100000 on two axes made load_sweep read 10^10 cases).
TEST(Sweep, AGridOfMoreThanTheBoundIsAnError) {
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: a, set: seed, range: {from: 0, step: 1, count: 10001}}\n"),
              HasSubstr(":12:7: sweep.grid[0]: the grid has 10001 cases with this axis, more than 10000"));
  EXPECT_THAT(error_of("sweep:\n  grid:\n    - {name: a, set: seed, range: {from: 0, step: 1, count: 100}}\n"
                       "    - {name: b, set: 'commands[1].vx', range: {from: 0, step: 0.001, count: 101}}\n"),
              HasSubstr(":13:7: sweep.grid[1]: the grid has 10100 cases with this axis"));
}

}  // namespace
}  // namespace legd::scenario
