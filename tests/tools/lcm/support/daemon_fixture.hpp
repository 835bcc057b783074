#pragma once
// The fixture of the tests that run a tool against the fake daemon: first the
// loopback-only guard (nothing is published unless it passes), then the daemon.

#include "child.hpp"
#include "fake_daemon.hpp"
#include "loopback.hpp"

#include <gtest/gtest.h>

#include <memory>

namespace legd::lcm_tools::testing {

class WithFakeDaemon : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NO_FATAL_FAILURE(require_loopback_only());
    daemon_ = std::make_unique<FakeDaemon>(FakeDaemon::sample_params());
  }
  /// Bound on one tool run; the tools' own timeouts are far shorter.
  static constexpr std::chrono::seconds kBound{10};
  std::unique_ptr<FakeDaemon> daemon_;
};

}  // namespace legd::lcm_tools::testing
