#include "legd/common/logging.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

TEST(Logging, UnknownLevelIsRejectedWithTheName) {
  try {
    legd::init_logging("legd-test-bad", "loud");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'loud'"), std::string::npos);
  }
}

TEST(Logging, NamedLoggersShareTheDefaultLevel) {
  legd::init_logging("legd-test", "warn");
  auto log = legd::logger("estimator");
  EXPECT_EQ(log->level(), spdlog::level::warn);
  EXPECT_EQ(legd::logger("estimator"), log);  // the same logger on the second call
}
