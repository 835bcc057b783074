// legd-ctl: operator commands to the daemon's mode machine, as mode_command_t on
// LEGD_MODE (utime = CLOCK_MONOTONIC us, one request_id per invocation). `walk`
// repeats MODE_CONTROL with the velocities at 20 Hz for --duration, then sends zero
// velocity (also on Ctrl-C). --wait-mode waits for robot_state_t.daemon_mode and prints
// the LEGD_EVENT events that quote the request_id; while it waits, a request that no
// event answered goes out again every second (LCM is UDP). Usage: tools/lcm/README.md.
//
// Exit status (docs/cli.md): 0 sent (and the mode was reached), 1 --wait-mode timed out
// or LCM failed, 2 usage error.

#include "legd/common/cli.hpp"
#include "legd/lcm_tools/cli.hpp"
#include "legd/lcm_tools/clock.hpp"
#include "legd/lcm_tools/names.hpp"
#include "legd/lcm_tools/session.hpp"
#include "legd/lcm_tools/summary.hpp"
#include "legd/controller/envelope.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd_msgs/event_t.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/robot_state_t.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace {

using namespace legd::lcm_tools;
namespace ch = legd::msgs::channel;
using Mode = legd_msgs::mode_command_t;

constexpr double kWalkPeriodS = 0.05;  // 20 Hz
constexpr double kResendS = 1.0;       // --wait-mode: a request not yet answered goes again

std::optional<std::int8_t> command_mode(const std::string& command) {
  if (command == "damp") return Mode::MODE_DAMPING;
  if (command == "idle") return Mode::MODE_IDLE;
  if (command == "stand") return Mode::MODE_STAND_UP;
  if (command == "sit") return Mode::MODE_SIT_DOWN;
  if (command == "estop") return Mode::MODE_ESTOP;
  if (command == "clear-estop") return Mode::MODE_CLEAR_ESTOP;
  if (command == "walk") return Mode::MODE_CONTROL;
  return std::nullopt;
}

/// Whether `text` contains `id` as a whole number (not part of a longer one).
bool quotes_id(const std::string& text, std::int64_t id) {
  const std::string digits = std::to_string(id);
  for (auto at = text.find(digits); at != std::string::npos; at = text.find(digits, at + 1)) {
    const bool digit_before = at > 0 && std::isdigit(static_cast<unsigned char>(text[at - 1]));
    const auto after = at + digits.size();
    const bool digit_after =
        after < text.size() && std::isdigit(static_cast<unsigned char>(text[after]));
    if (!digit_before && !digit_after) return true;
  }
  return false;
}

/// Watches LEGD_STATE for a daemon mode and LEGD_EVENT for events about our request.
class ModeWatch {
 public:
  ModeWatch(lcm::LCM& lcm, std::int8_t wanted, std::int64_t request_id, std::int64_t since_us)
      : wanted_(wanted),
        request_id_(request_id),
        since_us_(since_us),
        states_(lcm, ch::kState,
                [this](const lcm::ReceiveBuffer& b, const std::string&) { on_state(b); }),
        events_(lcm, ch::kEvent,
                [this](const lcm::ReceiveBuffer& b, const std::string&) { on_event(b); }) {}

  [[nodiscard]] bool reached() const { return reached_; }
  /// An event quoting the request said what became of it (accepted or refused), other
  /// than a refusal that a fresh copy would overcome (stale, from the future, queue full).
  [[nodiscard]] bool answered() const { return answered_; }
  [[nodiscard]] std::string last_seen() const {
    return last_mode_ ? mode_name(*last_mode_) : std::string("no robot_state_t received");
  }

 private:
  void on_state(const lcm::ReceiveBuffer& buffer) {
    legd_msgs::robot_state_t state{};
    if (!legd::msgs::try_decode(buffer.data, buffer.data_size, state)) return;
    if (state.utime < since_us_) return;  // sampled before our request: cannot show it
    last_mode_ = state.daemon_mode;
    if (state.daemon_mode == wanted_ && !reached_) {
      reached_ = true;
      std::printf("daemon mode %s (tick %lld)\n", mode_name(wanted_).c_str(),
                  static_cast<long long>(state.tick));
      std::fflush(stdout);
    }
  }
  void on_event(const lcm::ReceiveBuffer& buffer) {
    legd_msgs::event_t event{};
    if (!legd::msgs::try_decode(buffer.data, buffer.data_size, event)) return;
    if (!quotes_id(event.text, request_id_)) return;
    // 402 stale, 403 from the future, 411 queue full (docs/daemon.md): worth sending again.
    if (event.code != 402 && event.code != 403 && event.code != 411) answered_ = true;
    std::printf("event %s\n", summary(event).c_str());
    std::fflush(stdout);
  }

  std::int8_t wanted_;
  std::int64_t request_id_;
  std::int64_t since_us_;
  bool reached_ = false;
  bool answered_ = false;
  std::optional<std::int8_t> last_mode_;
  RawSubscription states_;
  RawSubscription events_;
};

/// The controller's envelope as the daemon's param_list_t declares it (controller/
/// envelope.*): asked for (a param_get_t of all parameters) and waited for at most
/// `wait_s`; nullopt if none came or the controller declares none.
std::optional<legd::controller::Envelope> daemon_envelope(lcm::LCM& lcm, double wait_s, std::int64_t request_id) {
  std::optional<legd::controller::Envelope> found;
  bool got = false;
  RawSubscription lists(lcm, ch::kParamList, [&](const lcm::ReceiveBuffer& b, const std::string&) {
    legd_msgs::param_list_t list{};
    if (!legd::msgs::try_decode(b.data, b.data_size, list)) return;
    got = true;
    legd::controller::Envelope e;
    for (const auto& p : list.params) (void)e.set(p.name, p.current_value);
    if (e.valid()) found = e;
  });
  legd_msgs::param_get_t all{};
  all.utime = monotonic_us();
  all.request_id = request_id;
  all.name = "";
  publish_or_throw(lcm, ch::kParamGet, all);
  handle_until(lcm, monotonic_s() + wait_s, [&] { return got; });
  return found;
}

int run(int argc, char** argv) {
  std::string url = legd::msgs::kUrl;
  std::string wait_mode_name;
  double timeout = 5.0;
  double vx = 0.0;
  double vy = 0.0;
  double yaw_rate = 0.0;
  double duration = 0.0;
  CLI::App app;
  legd::cli::setup(app, "legd-ctl",
                   "Operator commands to the daemon's mode machine, as mode_command_t on LEGD_MODE. 'walk' "
                   "repeats MODE_CONTROL with the velocities at 20 Hz for --duration seconds, then sends zero "
                   "velocity (also on Ctrl-C). --wait-mode waits until robot_state_t reports the mode and prints "
                   "the events about the request. tools/lcm/README.md.",
                   "  0  sent (and, with --wait-mode, the mode was reached)\n"
                   "  1  the mode was not reached within --timeout, or LCM failed\n"
                   "  2  usage error\n");
  legd::cli::add_lcm_url(app, url);
  auto* wait = app.add_option("--wait-mode", wait_mode_name,
                              "wait until robot_state_t reports this daemon mode")
                   ->type_name("MODE")
                   ->check(CLI::Validator(
                       [](std::string& text) {
                         const auto m = parse_mode(text);
                         if (!m || *m == Mode::MODE_CLEAR_ESTOP) {
                           return "unknown daemon mode '" + text + "' (" + std::string(mode_names_help()) + ")";
                         }
                         return std::string();
                       },
                       ""));
  legd::cli::add_timeout(app, timeout, "how long --wait-mode waits (default 5)")->needs(wait);
  app.require_subcommand(1, 1);
  const std::pair<const char*, const char*> simple[] = {
      {"damp", "DAMPING: joints damped, no stiffness"},
      {"idle", "IDLE: drives off (only from DAMPING)"},
      {"stand", "STAND_UP from lying, then CONTROL"},
      {"sit", "SIT_DOWN to the lying posture, then DAMPING"},
      {"estop", "ESTOP: damped and latched"},
      {"clear-estop", "leave ESTOP for DAMPING"},
  };
  for (const auto& [name, help] : simple) app.add_subcommand(name, help)->fallthrough();
  CLI::App* walk_cmd = app.add_subcommand("walk", "MODE_CONTROL with the velocities at 20 Hz for S seconds, "
                                                  "then zero velocity")
                           ->fallthrough();
  walk_cmd->add_option("--vx", vx, "forward velocity, heading frame (default 0)")
      ->type_name("M/S")
      ->check(legd::cli::real(-10, 10));
  walk_cmd->add_option("--vy", vy, "leftward velocity, heading frame (default 0)")
      ->type_name("M/S")
      ->check(legd::cli::real(-10, 10));
  walk_cmd->add_option("--yaw-rate", yaw_rate, "yaw rate about world z (default 0)")
      ->type_name("RAD/S")
      ->check(legd::cli::real(-10, 10));
  legd::cli::add_duration(*walk_cmd, duration, "how long to repeat the velocity command")->required();
  legd::cli::add_footer(app, "Examples",
                        "  legd-ctl --wait-mode control --timeout 60 stand\n\n"
                        "  legd-ctl walk --vx 0.3 --yaw-rate 0.2 --duration 5\n");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  const auto mode = command_mode(app.get_subcommands().front()->get_name());
  const bool walk = *mode == Mode::MODE_CONTROL;
  std::optional<std::int8_t> wanted;
  if (!wait_mode_name.empty()) wanted = parse_mode(wait_mode_name);

  stop_on_signals();
  const auto lcm = open_lcm(url);
  const std::int64_t request_id = fresh_request_id();
  std::unique_ptr<ModeWatch> watch;
  if (wanted) watch = std::make_unique<ModeWatch>(*lcm, *wanted, request_id, monotonic_us());

  legd_msgs::mode_command_t command{};
  command.request_id = request_id;
  command.requested_mode = *mode;
  const auto send = [&](double v_x, double v_y, double yaw) {
    command.vx = v_x;
    command.vy = v_y;
    command.yaw_rate = yaw;
    command.utime = monotonic_us();
    publish_or_throw(*lcm, ch::kMode, command);
  };
  const auto keep_handling = [&](double until_s) {
    handle_until(*lcm, until_s, [&] { return false; });
  };

  std::printf("%s request_id %lld\n", mode_name(*mode).c_str(), static_cast<long long>(request_id));
  if (walk && (vx != 0.0 || vy != 0.0 || yaw_rate != 0.0)) {
    // The same envelope as the daemon's: a command outside it is scaled into it here, and
    // said so; the daemon would do the same (and report it), never silently.
    if (const auto envelope = daemon_envelope(*lcm, 1.5, request_id)) {
      const double ask_x = vx, ask_y = vy, ask_w = yaw_rate;
      const double n = legd::controller::clamp_to_envelope(*envelope, vx, vy, yaw_rate);
      if (n > 1.0) {
        std::fprintf(stderr,
                     "legd-ctl: (vx %g, vy %g, yaw-rate %g) is outside the controller's envelope "
                     "(n = %.2f; forward %g, backward %g, sideways %g m/s, yaw %g rad/s): sending "
                     "(%.3f, %.3f, %.3f)\n",
                     ask_x, ask_y, ask_w, n, envelope->vx_forward, envelope->vx_backward, envelope->vy,
                     envelope->yaw_rate, vx, vy, yaw_rate);
      }
    }
  }
  if (walk) {
    // ceil(duration / period) commands at absolute times, so the rate does not drift.
    const auto commands = static_cast<long long>(std::ceil(duration / kWalkPeriodS - 1e-9));
    const double start = monotonic_s();
    long long sent = 0;
    while (sent < commands && !stop_requested()) {
      keep_handling(start + static_cast<double>(sent) * kWalkPeriodS);
      if (stop_requested()) break;
      send(vx, vy, yaw_rate);
      ++sent;
    }
    send(0.0, 0.0, 0.0);  // also after Ctrl-C: never leave the robot walking
    std::printf("walk: %lld velocity commands at 20 Hz, then zero velocity\n", sent);
  } else {
    send(0.0, 0.0, 0.0);
  }
  std::fflush(stdout);
  if (!watch) return legd::cli::kExitOk;

  // LCM is UDP, and a loaded daemon may take a request too late (stale): until the mode
  // is reached or an event says what became of the request, it goes out again every
  // second, same request_id, fresh utime (a mode request repeated is harmless: "already").
  const double deadline = monotonic_s() + timeout;
  bool reached = false;
  int sent = 1;
  while (!stop_requested()) {
    reached = handle_until(*lcm, std::min(deadline, monotonic_s() + kResendS), [&] { return watch->reached(); });
    if (reached || monotonic_s() >= deadline) break;
    if (!walk && !watch->answered()) {
      send(0.0, 0.0, 0.0);
      ++sent;
    }
  }
  if (sent > 1) std::printf("%s sent %d times\n", mode_name(*mode).c_str(), sent);
  if (!reached) {
    std::fprintf(stderr, "legd-ctl: daemon mode not %s within %g s (last seen: %s)\n",
                 mode_name(*wanted).c_str(), timeout, watch->last_seen().c_str());
    return legd::cli::kExitFailure;
  }
  return legd::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-ctl", [&] { return run(argc, argv); });
}
