// The fake daemon of the tool tests (fake_daemon.hpp).

#include "fake_daemon.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd/lcm_tools/clock.hpp>
#include <legd/lcm_tools/names.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <cstdlib>
#include <stdexcept>

namespace legd::lcm_tools::testing {

namespace ch = legd::msgs::channel;

namespace {

constexpr std::int64_t kMaxRequestAgeUs = 1'000'000;
constexpr auto kStatePeriod = std::chrono::milliseconds(20);

legd_msgs::param_desc_t param(const char* name, const char* unit, const char* description,
                              double min, double max, double value) {
  legd_msgs::param_desc_t p{};
  p.utime = monotonic_us();
  p.name = name;
  p.unit = unit;
  p.description = description;
  p.min_value = min;
  p.max_value = max;
  p.default_value = value;
  p.current_value = value;
  return p;
}

/// The ack to fill in for `request`, or nothing when the daemon is to stay silent.
template <class Request>
std::optional<legd_msgs::param_ack_t> ack_for(const Request& request, bool silent) {
  if (silent || request.name.starts_with("silent/")) return std::nullopt;
  legd_msgs::param_ack_t ack{};
  ack.request_id = request.request_id;
  ack.request_utime = request.utime;
  ack.name = request.name;
  ack.reason = "unknown parameter";
  return ack;
}

}  // namespace

std::vector<legd_msgs::param_desc_t> FakeDaemon::sample_params() {
  return {
      param("controller/base_kp_z", "N/m", "base height stiffness", 0.0, 5000.0, 1200.0),
      param("controller/friction_mu", "-", "friction coefficient in the QP", 0.1, 1.5, 0.6),
      param("daemon/velocity_timeout", "s", "how long a velocity command holds", 0.05, 2.0, 0.25)};
}

FakeDaemon::FakeDaemon(std::vector<legd_msgs::param_desc_t> params)
    : lcm_(legd::msgs::kUrl),
      params_(std::move(params)),
      mode_(legd_msgs::mode_command_t::MODE_DAMPING) {
  if (!lcm_.good()) throw std::runtime_error("fake daemon: cannot open LCM");
  lcm_.subscribe(ch::kParamGet, &FakeDaemon::on_get, this);
  lcm_.subscribe(ch::kParamSet, &FakeDaemon::on_set, this);
  lcm_.subscribe(ch::kMode, &FakeDaemon::on_mode, this);
  thread_ = std::thread([this] { run(); });
}

FakeDaemon::~FakeDaemon() {
  stop_ = true;
  thread_.join();
}

void FakeDaemon::run() {
  auto next_state = std::chrono::steady_clock::now();
  while (!stop_) {
    lcm_.handleTimeout(5);
    if (std::chrono::steady_clock::now() >= next_state) {
      publish_state();
      next_state += kStatePeriod;
    }
  }
}

void FakeDaemon::on_get(const lcm::ReceiveBuffer* buffer, const std::string&) {
  legd_msgs::param_get_t request{};
  if (!legd::msgs::try_decode(buffer->data, buffer->data_size, request)) return;
  std::lock_guard lock(mutex_);
  gets_.push_back(request);
  auto ack = ack_for(request, silent);
  if (!ack) return;
  if (request.name.empty()) {
    publish_list();
    ack->ok = true;
  }
  for (const auto& p : params_) {
    if (p.name == request.name) {
      ack->ok = true;
      ack->value = p.current_value;
    }
  }
  if (ack->ok) ack->reason.clear();
  ack->utime = monotonic_us();
  lcm_.publish(ch::kParamAck, &*ack);
}

void FakeDaemon::on_set(const lcm::ReceiveBuffer* buffer, const std::string&) {
  legd_msgs::param_set_t request{};
  if (!legd::msgs::try_decode(buffer->data, buffer->data_size, request)) return;
  std::lock_guard lock(mutex_);
  sets_.push_back(request);
  auto answer = ack_for(request, silent);
  if (!answer) return;
  legd_msgs::param_ack_t& ack = *answer;
  const std::int64_t now = monotonic_us();
  for (auto& p : params_) {
    if (p.name != request.name) continue;
    ack.value = p.current_value;
    if (stale_sets > 0) {
      --stale_sets;
      ack.reason = "stale: utime " + std::to_string(request.utime) + " is 1557751 us old (limit 500000 us)";
    } else if (std::llabs(now - request.utime) > kMaxRequestAgeUs) {
      ack.reason = "stale or future request";
    } else if (!(request.value >= p.min_value && request.value <= p.max_value)) {
      ack.reason =
          "out of range [" + std::to_string(p.min_value) + ", " + std::to_string(p.max_value) + "]";
    } else {
      p.current_value = request.value;
      p.utime = now;
      ack.ok = true;
      ack.reason.clear();
      ack.value = p.current_value;
    }
  }
  if (ack.ok) publish_list();
  ack.utime = monotonic_us();
  lcm_.publish(ch::kParamAck, &ack);
}

void FakeDaemon::on_mode(const lcm::ReceiveBuffer* buffer, const std::string&) {
  legd_msgs::mode_command_t request{};
  if (!legd::msgs::try_decode(buffer->data, buffer->data_size, request)) return;
  std::lock_guard lock(mutex_);
  modes_.push_back(request);
  if (lose_modes > 0) {
    --lose_modes;
    return;
  }
  if (!follow_modes || request.requested_mode == mode_) return;
  mode_ = request.requested_mode;
  legd_msgs::event_t event{};
  event.utime = monotonic_us();
  event.sequence = ++event_sequence_;
  event.severity = legd_msgs::event_t::SEVERITY_INFO;
  event.code = 100;
  event.source = "daemon/mode";
  event.text = "mode " + mode_name(mode_) + " (request " + std::to_string(request.request_id) + ")";
  lcm_.publish(ch::kEvent, &event);
}

void FakeDaemon::publish_list() {
  legd_msgs::param_list_t list{};
  list.utime = monotonic_us();
  list.params = params_;
  list.num_params = static_cast<std::int32_t>(params_.size());
  lcm_.publish(ch::kParamList, &list);
}

void FakeDaemon::publish_state() {
  legd_msgs::robot_state_t state{};
  {
    std::lock_guard lock(mutex_);
    state.daemon_mode = mode_;
    state.tick = ++tick_;
  }
  state.utime = monotonic_us();
  state.base_valid = 1;
  state.base_position[2] = 0.5;
  lcm_.publish(ch::kState, &state);
}

std::vector<legd_msgs::param_get_t> FakeDaemon::gets() const {
  std::lock_guard lock(mutex_);
  return gets_;
}

std::vector<legd_msgs::param_set_t> FakeDaemon::sets() const {
  std::lock_guard lock(mutex_);
  return sets_;
}

std::vector<legd_msgs::mode_command_t> FakeDaemon::modes() const {
  std::lock_guard lock(mutex_);
  return modes_;
}

std::optional<double> FakeDaemon::current(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const auto& p : params_) {
    if (p.name == name) return p.current_value;
  }
  return std::nullopt;
}

bool FakeDaemon::wait_for(const std::function<bool()>& ready,
                          std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace legd::lcm_tools::testing
