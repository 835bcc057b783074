// legd::cli (docs/cli.md): exit statuses, where help and errors go, strict numbers.

#include "legd/common/cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

struct Result {
  std::optional<int> status;
  std::string out;
  std::string err;
};

/// Parses `args` (program name first) with stdout and stderr captured.
Result parse(CLI::App& app, std::vector<const char*> args) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Result r;
  r.status = legd::cli::parse(app, static_cast<int>(args.size()), args.data());
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

struct Demo {
  CLI::App app;
  double speed = 1.0;
  double duration = 0.0;
  std::uint64_t ticks = 0;
  std::vector<std::string> ifaces;
  std::string file;
  Demo() {
    legd::cli::setup(app, "legd-demo", "A demonstration program.");
    app.add_option("--speed", speed, "speed [m/s]")->type_name("M/S")->check(legd::cli::real(-1.5, 1.5));
    legd::cli::add_duration(app, duration, "stop after S seconds");
    legd::cli::add_ticks(app, ticks, "stop after N ticks");
    legd::cli::add_iface(app, ifaces);
    app.add_option("FILE", file, "a file")->check(legd::cli::existing_file());
  }
};

TEST(Cli, HelpGoesToStdoutWithUsageFirstAndExitsZero) {
  Demo d;
  const Result r = parse(d.app, {"legd-demo", "--help"});
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.rfind("Usage: legd-demo [OPTIONS] [FILE]", 0), 0u) << r.out;
  for (const char* part : {"A demonstration program.", "Options:", "-h, --help", "--version",
                           "--speed M/S", "--iface BUS=IFACE", "Exit status:", "2  usage error"}) {
    EXPECT_NE(r.out.find(part), std::string::npos) << part << " in\n" << r.out;
  }
}

TEST(Cli, HelpWinsOverBadOptionsAfterIt) {
  Demo d;
  EXPECT_EQ(parse(d.app, {"legd-demo", "--help", "--speed", "nan"}).status, 0);
}

TEST(Cli, VersionIsOneLineOnStdout) {
  Demo d;
  const Result r = parse(d.app, {"legd-demo", "--version"});
  ASSERT_EQ(r.status, 0);
  EXPECT_EQ(r.out, legd::cli::version_line("legd-demo") + "\n");
  EXPECT_EQ(r.out.rfind("legd-demo (legd) ", 0), 0u);
}

TEST(Cli, GoodLineParsesAndCarriesOn) {
  Demo d;
  const Result r = parse(d.app, {"legd-demo", "--speed", "-0.5", "--duration=2.5", "--ticks", "10",
                                 "--iface", "can0=vcan0", "--iface", "can1=vcan1"});
  ASSERT_EQ(r.status, std::nullopt) << r.err;
  EXPECT_DOUBLE_EQ(d.speed, -0.5);
  EXPECT_DOUBLE_EQ(d.duration, 2.5);
  EXPECT_EQ(d.ticks, 10u);
  EXPECT_EQ(legd::cli::iface_pairs(d.ifaces),
            (std::vector<std::pair<std::string, std::string>>{{"can0", "vcan0"}, {"can1", "vcan1"}}));
}

TEST(Cli, UsageErrorsExitTwoWithOneLineAndHintOnStderr) {
  const std::vector<std::vector<const char*>> bad = {
      {"legd-demo", "--bogus"},
      {"legd-demo", "--speed"},
      {"legd-demo", "--speed", "fast"},
      {"legd-demo", "--speed", "nan"},
      {"legd-demo", "--speed", "inf"},
      {"legd-demo", "--speed", "2"},
      {"legd-demo", "--speed", "1.5x"},
      {"legd-demo", "--duration", "-1"},
      {"legd-demo", "--duration", "0"},
      {"legd-demo", "--duration", "nan"},
      {"legd-demo", "--ticks", "-5"},
      {"legd-demo", "--ticks", "0"},
      {"legd-demo", "--ticks", "0x10"},
      {"legd-demo", "--ticks", "010"},  // CLI11 alone would read 8
      {"legd-demo", "--ticks", "1e3"},
      {"legd-demo", "--ticks", "99999999999999999999999"},
      {"legd-demo", "--iface", "can0"},
      {"legd-demo", "--iface", "=vcan0"},
      {"legd-demo", "--iface", "can0=a=b"},
      {"legd-demo", "/no/such/file"},
      {"legd-demo", "a", "b"},
  };
  for (const auto& args : bad) {
    Demo d;
    const Result r = parse(d.app, args);
    std::string line;
    for (const char* a : args) line += std::string(a) + " ";
    EXPECT_EQ(r.status, 2) << line;
    EXPECT_EQ(r.out, "") << line;
    EXPECT_EQ(r.err.rfind("legd-demo: error: ", 0), 0u) << line << "\n" << r.err;
    EXPECT_NE(r.err.find("Run with --help"), std::string::npos) << r.err;
  }
}

TEST(Cli, ErrorsNameTheOptionAndTheText) {
  Demo d;
  const Result r = parse(d.app, {"legd-demo", "--ticks", "-5"});
  EXPECT_NE(r.err.find("--ticks"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'-5' is not a whole number"), std::string::npos) << r.err;
  Demo e;
  const Result s = parse(e.app, {"legd-demo", "--speed", "9"});
  EXPECT_NE(s.err.find("'9' is out of range [-1.5, 1.5]"), std::string::npos) << s.err;
}

TEST(Cli, RunMapsExceptionsToStatuses) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(legd::cli::run("p", [] { return 0; }), 0);
  EXPECT_EQ(legd::cli::run("p", []() -> int { throw legd::cli::UsageError("two modes"); }), 2);
  EXPECT_EQ(legd::cli::run("p", []() -> int { throw std::runtime_error("cannot open can0"); }), 1);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("p: error: two modes\nRun with --help"), std::string::npos) << err;
  EXPECT_NE(err.find("p: error: cannot open can0\n"), std::string::npos) << err;
}

TEST(Cli, IfacePairsRefuseANameGivenTwice) {
  EXPECT_THROW(legd::cli::iface_pairs({"can0=vcan0", "can0=vcan1"}), legd::cli::UsageError);
}

TEST(Cli, StrictNumberParsers) {
  EXPECT_DOUBLE_EQ(legd::cli::parse_real("1e-3", 0, 1), 1e-3);
  EXPECT_THROW(legd::cli::parse_real(" 1", 0, 2), std::invalid_argument);
  EXPECT_THROW(legd::cli::parse_real("", 0, 2), std::invalid_argument);
  EXPECT_THROW(legd::cli::parse_real("-nan", -1, 1), std::invalid_argument);
  EXPECT_THROW(legd::cli::parse_real("1e999", -1, 1e300), std::invalid_argument);
  EXPECT_EQ(legd::cli::parse_whole("18446744073709551615", 0, UINT64_MAX), UINT64_MAX);
  EXPECT_THROW(legd::cli::parse_whole("18446744073709551616", 0, UINT64_MAX), std::invalid_argument);
  EXPECT_THROW(legd::cli::parse_whole("+1", 0, 9), std::invalid_argument);
}

}  // namespace
