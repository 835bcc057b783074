#pragma once
// The guard every networked tool test runs first: this network namespace has only `lo`,
// up with multicast (tools/netns-run makes it so), so nothing a test or a tool it starts
// publishes can leave the machine.

namespace legd::lcm_tools::testing {

/// gtest ASSERTs: only `lo`, up, multicast on. Call through ASSERT_NO_FATAL_FAILURE.
void require_loopback_only();

}  // namespace legd::lcm_tools::testing
