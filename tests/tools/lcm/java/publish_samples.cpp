// Publishes one sample of every legd_msgs type (tests/lcmtypes/sample_messages.hpp) on its
// channel (param_desc_t, which travels inside param_list_t, on LEGD_TEST_PARAM_DESC),
// three times 20 ms apart, for lcm_spy_test.sh to log with lcm-logger. Inside netns-run.
#include "sample_messages.hpp"

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

int main() {
  lcm::LCM lcm(legd::msgs::kUrl);
  if (!lcm.good()) {
    std::fprintf(stderr, "publish_samples: cannot open LCM\n");
    return 1;
  }
  namespace ch = legd::msgs::channel;
  namespace t = legd::testing;
  int failures = 0;
  for (int round = 0; round < 3; ++round) {
    const auto robot_state = t::sample_robot_state();
    const auto robot_info = t::sample_robot_info();
    const auto command = t::sample_joint_command();
    const auto status = t::sample_controller_status();
    const auto timing = t::sample_loop_timing();
    const auto event = t::sample_event();
    const auto desc = t::sample_param_desc();
    const auto list = t::sample_param_list();
    const auto get = t::sample_param_get();
    const auto set = t::sample_param_set();
    const auto ack = t::sample_param_ack();
    const auto mode = t::sample_mode_command();
    const auto health = t::sample_can_health();
    failures += lcm.publish(ch::kState, &robot_state) != 0;
    failures += lcm.publish(ch::kRobotInfo, &robot_info) != 0;
    failures += lcm.publish(ch::kCommand, &command) != 0;
    failures += lcm.publish(ch::kStatus, &status) != 0;
    failures += lcm.publish(ch::kTiming, &timing) != 0;
    failures += lcm.publish(ch::kEvent, &event) != 0;
    failures += lcm.publish("LEGD_TEST_PARAM_DESC", &desc) != 0;
    failures += lcm.publish(ch::kParamList, &list) != 0;
    failures += lcm.publish(ch::kParamGet, &get) != 0;
    failures += lcm.publish(ch::kParamSet, &set) != 0;
    failures += lcm.publish(ch::kParamAck, &ack) != 0;
    failures += lcm.publish(ch::kMode, &mode) != 0;
    failures += lcm.publish(ch::kCanHealth, &health) != 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return failures == 0 ? 0 : 1;
}
