// Writes corpus/lcm_intake: one file per legd_msgs type (a filled-in sample from
// tests/lcmtypes), and requests the intake accepts, each prefixed with the byte that
// selects its channel in fuzz_lcm_intake.cpp. Not built by default:
//   cmake --build build --target fuzz_write_lcm_seeds && build/tests/fuzz/fuzz_write_lcm_seeds tests/fuzz/corpus/lcm_intake
#include <cstdio>
#include <fstream>
#include <string>

#include "sample_messages.hpp"

namespace {

constexpr std::int64_t kNow = 1'000'000'000;  // fuzz_lcm_intake.cpp's clock

std::string dir;

template <class Message>
void write(const std::string& name, int which, const Message& message) {
  const std::vector<std::uint8_t> bytes = legd::testing::encode(message);
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(which));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  dir = argv[1];
  using namespace legd::testing;
  write("sample_mode_command_t", 0, sample_mode_command());
  write("sample_param_set_t", 1, sample_param_set());
  write("sample_param_get_t", 2, sample_param_get());
  write("sample_robot_state_t", 3, sample_robot_state());
  write("sample_robot_info_t", 4, sample_robot_info());
  write("sample_joint_command_t", 5, sample_joint_command());
  write("sample_controller_status_t", 6, sample_controller_status());
  write("sample_loop_timing_t", 7, sample_loop_timing());
  write("sample_event_t", 8, sample_event());
  write("sample_param_desc_t", 9, sample_param_desc());
  write("sample_param_list_t", 10, sample_param_list());
  write("sample_param_ack_t", 11, sample_param_ack());

  legd_msgs::mode_command_t walk{};
  walk.utime = kNow - 1000;
  walk.request_id = 7;
  walk.requested_mode = legd_msgs::mode_command_t::MODE_CONTROL;
  walk.vx = 0.3;
  walk.vy = -0.1;
  walk.yaw_rate = 0.5;
  write("accepted_walk", 0, walk);
  legd_msgs::param_set_t set{};
  set.utime = kNow;
  set.request_id = 8;
  set.name = "controller/torso.kp_z";
  set.value = 1200.0;
  write("accepted_set", 1, set);
  set.name = "controller/gait.steps";
  set.value = 3.0;
  write("accepted_set_integer", 1, set);
  set.name = "controller/compensation.enabled";
  set.value = 1.0;
  write("accepted_set_boolean", 1, set);
  legd_msgs::param_get_t get{};
  get.utime = kNow + 5000;
  get.request_id = 9;
  write("accepted_get_all", 2, get);
  get.name = "daemon/height_offset";
  write("accepted_get", 2, get);
  return 0;
}
