#include "sample_messages.hpp"

#include <gmock/gmock.h>

#include <cstddef>

namespace legd::testing {
namespace {

// Hands out distinct, exactly representable values: k/8 fits a float's mantissa for
// every k used here, so float and double fields compare exactly after a round trip.
class Counter {
 public:
  explicit Counter(int start) : k_(start) {}
  double real() {
    const int k = next();
    // Every third value negative, so sign bits are exercised too.
    return 0.125 * static_cast<double>(k) * (k % 3 == 0 ? -1.0 : 1.0);
  }
  float real_f() { return static_cast<float>(real()); }
  std::int32_t i32() { return static_cast<std::int32_t>(next()); }
  std::int64_t i64() { return std::int64_t{1'000'000'007} * next(); }  // beyond 32 bits
  template <std::size_t N>
  void fill(double (&a)[N]) {
    for (auto& x : a) x = real();
  }
  template <std::size_t N>
  void fill(float (&a)[N]) {
    for (auto& x : a) x = real_f();
  }
  std::vector<double> reals(int n) {
    std::vector<double> v(static_cast<std::size_t>(n));
    for (auto& x : v) x = real();
    return v;
  }

 private:
  int next() { return ++k_; }
  int k_;
};

}  // namespace

legd_msgs::robot_state_t sample_robot_state(int n) {
  Counter c(100);
  legd_msgs::robot_state_t m{};
  m.utime = c.i64();
  m.tick = c.i64();
  m.daemon_mode = legd_msgs::mode_command_t::MODE_CONTROL;
  m.num_joints = n;
  m.q = c.reals(n);
  m.dq = c.reals(n);
  m.tau = c.reals(n);
  for (int j = 0; j < n; ++j) {
    m.temperature.push_back(c.real_f());
    const std::int32_t stale = j % 2 ? std::int32_t{legd_msgs::robot_state_t::JOINT_STALE} : 0;
    m.joint_status.push_back(std::int32_t{legd_msgs::robot_state_t::JOINT_ENABLED} | stale);
    m.joint_reply_age_us.push_back(c.i32());
  }
  c.fill(m.imu_orientation);
  c.fill(m.imu_angular_velocity);
  c.fill(m.imu_linear_acceleration);
  m.imu_age_us = c.i32();
  m.base_valid = 1;
  c.fill(m.base_position);
  c.fill(m.base_orientation);
  c.fill(m.base_linear_velocity);
  c.fill(m.base_angular_velocity);
  c.fill(m.base_covariance_diag);
  m.foot_contact[0] = 1;
  m.foot_contact[1] = 0;
  m.foot_contact[2] = 1;
  m.foot_contact[3] = 1;
  c.fill(m.foot_contact_probability);
  return m;
}

legd_msgs::robot_info_t sample_robot_info(int n) {
  legd_msgs::robot_info_t m{};
  m.utime = 4'000'000'123;
  m.robot_name = "anymal_c";
  m.controller_name = "wbc_qp";
  m.num_joints = n;
  static const char* const kLegs[] = {"LF", "RF", "LH", "RH"};
  static const char* const kJoints[] = {"HAA", "HFE", "KFE"};
  for (int j = 0; j < n; ++j) {
    m.joint_names.push_back(std::string(kLegs[(j / 3) % 4]) + "_" + kJoints[j % 3] +
                            (j >= 12 ? "_" + std::to_string(j) : ""));
  }
  for (int f = 0; f < 4; ++f) m.foot_names[f] = std::string(kLegs[f]) + "_FOOT";
  return m;
}

legd_msgs::joint_command_t sample_joint_command(int n) {
  Counter c(300);
  legd_msgs::joint_command_t m{};
  m.utime = c.i64();
  m.tick = c.i64();
  m.num_joints = n;
  for (int j = 0; j < n; ++j) {
    // Every mode appears, the highest value included.
    m.mode.push_back(static_cast<std::int8_t>(j % 5));
  }
  m.tau = c.reals(n);
  m.q = c.reals(n);
  m.dq = c.reals(n);
  m.kp = c.reals(n);
  m.kd = c.reals(n);
  return m;
}

legd_msgs::controller_status_t sample_controller_status(int n) {
  Counter c(500);
  legd_msgs::controller_status_t m{};
  m.utime = c.i64();
  m.tick = c.i64();
  m.qp_cost = c.real();
  m.qp_iterations = c.i32();
  m.qp_status = legd_msgs::controller_status_t::QP_MAX_ITERATIONS;
  m.num_active_constraints = n;
  for (int i = 0; i < n; ++i) m.active_constraints.push_back(3 * i + 1);
  m.disturbance_compensation = 1;
  c.fill(m.disturbance_wrench);
  c.fill(m.base_position_error);
  c.fill(m.base_orientation_error);
  c.fill(m.base_linear_velocity_error);
  c.fill(m.base_angular_velocity_error);
  for (auto& foot : m.swing_position_error) c.fill(foot);
  for (auto& foot : m.swing_velocity_error) c.fill(foot);
  m.contact_state[0] = legd_msgs::controller_status_t::CONTACT_STANCE;
  m.contact_state[1] = legd_msgs::controller_status_t::CONTACT_SWING;
  m.contact_state[2] = legd_msgs::controller_status_t::CONTACT_EARLY_TOUCHDOWN;
  m.contact_state[3] = legd_msgs::controller_status_t::CONTACT_LOST;
  m.time_model_us = c.real_f();
  m.time_estimator_us = c.real_f();
  m.time_qp_setup_us = c.real_f();
  m.time_qp_solve_us = c.real_f();
  m.time_total_us = c.real_f();
  return m;
}

legd_msgs::loop_timing_t sample_loop_timing() {
  Counter c(700);
  legd_msgs::loop_timing_t m{};
  m.utime = c.i64();
  m.first_tick = c.i64();
  m.window_ticks = 400;
  m.period_target_us = 2500;
  m.period_mean_us = c.real_f();
  m.period_min_us = c.real_f();
  m.period_max_us = c.real_f();
  m.tick_duration_mean_us = c.real_f();
  m.tick_duration_p99_us = c.real_f();
  m.tick_duration_max_us = c.real_f();
  m.wakeup_latency_mean_us = c.real_f();
  m.wakeup_latency_p50_us = c.real_f();
  m.wakeup_latency_p90_us = c.real_f();
  m.wakeup_latency_p99_us = c.real_f();
  m.wakeup_latency_p999_us = c.real_f();
  m.wakeup_latency_max_us = c.real_f();
  m.overrun_count = c.i64();
  m.missed_periods = c.i64();
  return m;
}

legd_msgs::event_t sample_event() {
  legd_msgs::event_t m{};
  m.utime = 5'000'000'777;
  m.sequence = 42;
  m.severity = legd_msgs::event_t::SEVERITY_ERROR;
  m.code = 0x2301;
  m.source = "drivers/can0/LF_KFE";
  m.text = "drive fault: over-temperature (92.5 \xc2\xb0""C)";  // UTF-8 degree sign
  return m;
}

legd_msgs::param_desc_t sample_param_desc(int index) {
  Counter c(900 + 10 * index);
  legd_msgs::param_desc_t m{};
  m.utime = c.i64();
  m.name = "controller/gain_" + std::to_string(index);
  m.unit = index % 2 ? "N/m" : "Nm s/rad";
  m.description = "stiffness of the virtual spring number " + std::to_string(index);
  m.min_value = c.real();
  m.max_value = c.real();
  m.default_value = c.real();
  m.current_value = c.real();
  return m;
}

legd_msgs::param_list_t sample_param_list(int n) {
  legd_msgs::param_list_t m{};
  m.utime = 6'000'000'001;
  m.num_params = n;
  for (int i = 0; i < n; ++i) m.params.push_back(sample_param_desc(i));
  return m;
}

legd_msgs::param_get_t sample_param_get() {
  legd_msgs::param_get_t m{};
  m.utime = 7'000'000'003;
  m.request_id = 17;
  m.name = "controller/base_kp_z";
  return m;
}

legd_msgs::param_set_t sample_param_set() {
  legd_msgs::param_set_t m{};
  m.utime = 7'000'000'005;
  m.request_id = 18;
  m.name = "controller/base_kp_z";
  m.value = 1234.5;
  return m;
}

legd_msgs::param_ack_t sample_param_ack() {
  legd_msgs::param_ack_t m{};
  m.utime = 7'000'000'011;
  m.request_id = 18;
  m.request_utime = 7'000'000'005;
  m.name = "controller/base_kp_z";
  m.ok = 0;
  m.reason = "out of range [0, 1000]";
  m.value = 800.25;
  return m;
}

legd_msgs::mode_command_t sample_mode_command() {
  legd_msgs::mode_command_t m{};
  m.utime = 8'000'000'013;
  m.request_id = 99;
  m.requested_mode = legd_msgs::mode_command_t::MODE_CLEAR_ESTOP;
  m.vx = 0.75;
  m.vy = -0.25;
  m.yaw_rate = 0.5;
  return m;
}

legd_msgs::can_health_t sample_can_health(int n) {
  Counter c(1300);
  legd_msgs::can_health_t m{};
  m.utime = c.i64();
  m.tick = c.i64();
  m.num_buses = n;
  for (int b = 0; b < n; ++b) {
    m.bus_name.push_back("can" + std::to_string(b));
    m.state.push_back(static_cast<std::int8_t>(b % 4));  // every STATE_*
    m.tx_fail_run.push_back(c.i32());
  }
  for (auto* field : {&m.tx_frames, &m.tx_dropped, &m.tx_no_buffer, &m.tx_would_block, &m.tx_errors,
                      &m.rx_frames, &m.rx_overflow, &m.rx_error_frames, &m.rx_bad_frames, &m.rx_errors,
                      &m.bus_off, &m.error_passive, &m.error_warning, &m.controller_overflow}) {
    for (int b = 0; b < n; ++b) field->push_back(c.i64());
  }
  return m;
}

// ---- comparisons ----

#define EXPECT_FIELD(f) EXPECT_EQ(actual.f, expected.f) << #f
#define EXPECT_ARRAY(f) EXPECT_THAT(actual.f, ::testing::ElementsAreArray(expected.f)) << #f

void expect_same(const legd_msgs::robot_state_t& expected, const legd_msgs::robot_state_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(tick);
  EXPECT_FIELD(daemon_mode);
  EXPECT_FIELD(num_joints);
  EXPECT_FIELD(q);
  EXPECT_FIELD(dq);
  EXPECT_FIELD(tau);
  EXPECT_FIELD(temperature);
  EXPECT_FIELD(joint_status);
  EXPECT_FIELD(joint_reply_age_us);
  EXPECT_ARRAY(imu_orientation);
  EXPECT_ARRAY(imu_angular_velocity);
  EXPECT_ARRAY(imu_linear_acceleration);
  EXPECT_FIELD(imu_age_us);
  EXPECT_FIELD(base_valid);
  EXPECT_ARRAY(base_position);
  EXPECT_ARRAY(base_orientation);
  EXPECT_ARRAY(base_linear_velocity);
  EXPECT_ARRAY(base_angular_velocity);
  EXPECT_ARRAY(base_covariance_diag);
  EXPECT_ARRAY(foot_contact);
  EXPECT_ARRAY(foot_contact_probability);
}

void expect_same(const legd_msgs::robot_info_t& expected, const legd_msgs::robot_info_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(robot_name);
  EXPECT_FIELD(controller_name);
  EXPECT_FIELD(num_joints);
  EXPECT_FIELD(joint_names);
  EXPECT_ARRAY(foot_names);
}

void expect_same(const legd_msgs::joint_command_t& expected,
                 const legd_msgs::joint_command_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(tick);
  EXPECT_FIELD(num_joints);
  EXPECT_FIELD(mode);
  EXPECT_FIELD(tau);
  EXPECT_FIELD(q);
  EXPECT_FIELD(dq);
  EXPECT_FIELD(kp);
  EXPECT_FIELD(kd);
}

void expect_same(const legd_msgs::controller_status_t& expected,
                 const legd_msgs::controller_status_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(tick);
  EXPECT_FIELD(qp_cost);
  EXPECT_FIELD(qp_iterations);
  EXPECT_FIELD(qp_status);
  EXPECT_FIELD(num_active_constraints);
  EXPECT_FIELD(active_constraints);
  EXPECT_FIELD(disturbance_compensation);
  EXPECT_ARRAY(disturbance_wrench);
  EXPECT_ARRAY(base_position_error);
  EXPECT_ARRAY(base_orientation_error);
  EXPECT_ARRAY(base_linear_velocity_error);
  EXPECT_ARRAY(base_angular_velocity_error);
  for (int foot = 0; foot < 4; ++foot) {
    EXPECT_ARRAY(swing_position_error[foot]) << " foot " << foot;
    EXPECT_ARRAY(swing_velocity_error[foot]) << " foot " << foot;
  }
  EXPECT_ARRAY(contact_state);
  EXPECT_FIELD(time_model_us);
  EXPECT_FIELD(time_estimator_us);
  EXPECT_FIELD(time_qp_setup_us);
  EXPECT_FIELD(time_qp_solve_us);
  EXPECT_FIELD(time_total_us);
}

void expect_same(const legd_msgs::loop_timing_t& expected, const legd_msgs::loop_timing_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(first_tick);
  EXPECT_FIELD(window_ticks);
  EXPECT_FIELD(period_target_us);
  EXPECT_FIELD(period_mean_us);
  EXPECT_FIELD(period_min_us);
  EXPECT_FIELD(period_max_us);
  EXPECT_FIELD(tick_duration_mean_us);
  EXPECT_FIELD(tick_duration_p99_us);
  EXPECT_FIELD(tick_duration_max_us);
  EXPECT_FIELD(wakeup_latency_mean_us);
  EXPECT_FIELD(wakeup_latency_p50_us);
  EXPECT_FIELD(wakeup_latency_p90_us);
  EXPECT_FIELD(wakeup_latency_p99_us);
  EXPECT_FIELD(wakeup_latency_p999_us);
  EXPECT_FIELD(wakeup_latency_max_us);
  EXPECT_FIELD(overrun_count);
  EXPECT_FIELD(missed_periods);
}

void expect_same(const legd_msgs::event_t& expected, const legd_msgs::event_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(sequence);
  EXPECT_FIELD(severity);
  EXPECT_FIELD(code);
  EXPECT_FIELD(source);
  EXPECT_FIELD(text);
}

void expect_same(const legd_msgs::param_desc_t& expected, const legd_msgs::param_desc_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(name);
  EXPECT_FIELD(unit);
  EXPECT_FIELD(description);
  EXPECT_FIELD(min_value);
  EXPECT_FIELD(max_value);
  EXPECT_FIELD(default_value);
  EXPECT_FIELD(current_value);
}

void expect_same(const legd_msgs::param_list_t& expected, const legd_msgs::param_list_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(num_params);
  ASSERT_EQ(actual.params.size(), expected.params.size());
  for (std::size_t i = 0; i < expected.params.size(); ++i) {
    SCOPED_TRACE("params[" + std::to_string(i) + "]");
    expect_same(expected.params[i], actual.params[i]);
  }
}

void expect_same(const legd_msgs::param_get_t& expected, const legd_msgs::param_get_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(request_id);
  EXPECT_FIELD(name);
}

void expect_same(const legd_msgs::param_set_t& expected, const legd_msgs::param_set_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(request_id);
  EXPECT_FIELD(name);
  EXPECT_FIELD(value);
}

void expect_same(const legd_msgs::param_ack_t& expected, const legd_msgs::param_ack_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(request_id);
  EXPECT_FIELD(request_utime);
  EXPECT_FIELD(name);
  EXPECT_FIELD(ok);
  EXPECT_FIELD(reason);
  EXPECT_FIELD(value);
}

void expect_same(const legd_msgs::mode_command_t& expected,
                 const legd_msgs::mode_command_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(request_id);
  EXPECT_FIELD(requested_mode);
  EXPECT_FIELD(vx);
  EXPECT_FIELD(vy);
  EXPECT_FIELD(yaw_rate);
}

void expect_same(const legd_msgs::can_health_t& expected, const legd_msgs::can_health_t& actual) {
  EXPECT_FIELD(utime);
  EXPECT_FIELD(tick);
  EXPECT_FIELD(num_buses);
  EXPECT_ARRAY(bus_name);
  EXPECT_ARRAY(state);
  EXPECT_ARRAY(tx_fail_run);
  EXPECT_ARRAY(tx_frames);
  EXPECT_ARRAY(tx_dropped);
  EXPECT_ARRAY(tx_no_buffer);
  EXPECT_ARRAY(tx_would_block);
  EXPECT_ARRAY(tx_errors);
  EXPECT_ARRAY(rx_frames);
  EXPECT_ARRAY(rx_overflow);
  EXPECT_ARRAY(rx_error_frames);
  EXPECT_ARRAY(rx_bad_frames);
  EXPECT_ARRAY(rx_errors);
  EXPECT_ARRAY(bus_off);
  EXPECT_ARRAY(error_passive);
  EXPECT_ARRAY(error_warning);
  EXPECT_ARRAY(controller_overflow);
}

#undef EXPECT_FIELD
#undef EXPECT_ARRAY

}  // namespace legd::testing
