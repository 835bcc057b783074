// legd-tune: lists, reads and sets the daemon's tunable parameters over LCM
// (param_get_t / param_set_t on LEGD_PARAM_GET / LEGD_PARAM_SET, answered by one
// param_ack_t with the same request_id on LEGD_PARAM_ACK; the list is param_list_t on
// LEGD_PARAM_LIST). Protocol: lcmtypes/README.md, "Parameters". Usage: tools/lcm/README.md.
//
// Exit status (docs/cli.md): 0 answered / accepted, 1 refused (the reason is printed) or no
// answer within --timeout, 2 usage error.

#include "legd/common/cli.hpp"
#include "legd/lcm_tools/cli.hpp"
#include "legd/lcm_tools/clock.hpp"
#include "legd/lcm_tools/session.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_get_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/param_set_t.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace legd::lcm_tools;
namespace ch = legd::msgs::channel;
constexpr double kResendInterval = 1.0;  // [s] a request without an answer goes out again

/// What came back for one request: its ack and, if asked for, a list sent after it.
class ParamReplies {
 public:
  ParamReplies(lcm::LCM& lcm, std::int64_t request_id, bool want_list)
      : request_id_(request_id),
        want_list_(want_list),
        acks_(lcm, ch::kParamAck,
              [this](const lcm::ReceiveBuffer& b, const std::string&) { on_ack(b); }),
        lists_(lcm, ch::kParamList,
               [this](const lcm::ReceiveBuffer& b, const std::string&) { on_list(b); }) {}

  [[nodiscard]] bool complete() const { return ack && (!want_list_ || list); }

  std::optional<legd_msgs::param_ack_t> ack;
  std::optional<legd_msgs::param_list_t> list;
  long long undecodable = 0;
  long long late_refusals = 0;  ///< refused as stale, from the future or queue full

 private:
  void on_ack(const lcm::ReceiveBuffer& buffer) {
    legd_msgs::param_ack_t message{};
    if (!legd::msgs::try_decode(buffer.data, buffer.data_size, message)) {
      ++undecodable;
    } else if (message.request_id == request_id_) {
      // Refused for when it arrived, not for what it asks (docs/daemon.md: stale, from the
      // future, queue full; a loaded machine delays a datagram by seconds): as if lost, so
      // the copy sent next, with a fresh utime, gets the answer.
      if (!message.ok && (message.reason.starts_with("stale") || message.reason.starts_with("from the future") ||
                          message.reason.starts_with("queue full"))) {
        ++late_refusals;
        return;
      }
      ack = std::move(message);
    }
  }
  void on_list(const lcm::ReceiveBuffer& buffer) {
    legd_msgs::param_list_t message{};
    if (!legd::msgs::try_decode(buffer.data, buffer.data_size, message)) {
      ++undecodable;
    } else if (want_list_) {
      list = std::move(message);  // any list after the request: the newest wins
    }
  }

  std::int64_t request_id_;
  bool want_list_;
  RawSubscription acks_;
  RawSubscription lists_;
};

std::string number(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

void print_table(const legd_msgs::param_list_t& list) {
  std::vector<std::vector<std::string>> rows = {
      {"NAME", "CURRENT", "DEFAULT", "MIN", "MAX", "UNIT", "DESCRIPTION"}};
  for (const auto& p : list.params) {
    rows.push_back({p.name, number(p.current_value), number(p.default_value), number(p.min_value),
                    number(p.max_value), p.unit, p.description});
  }
  std::vector<std::size_t> widths(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) widths[i] = std::max(widths[i], row[i].size());
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(widths[i] - row[i].size() + 2, ' ');
    }
    std::cout << line << '\n';
  }
  if (list.params.empty()) std::cout << "(the daemon declares no parameters)\n";
}

int run(int argc, char** argv) {
  std::string url = legd::msgs::kUrl;
  double timeout = 2.0;
  std::string name;
  double value = 0.0;
  CLI::App app;
  legd::cli::setup(app, "legd-tune",
                   "Lists, reads and sets the daemon's tunable parameters over LCM (param_get_t / param_set_t, "
                   "answered by a param_ack_t; lcmtypes/README.md, \"Parameters\"). A request without an answer "
                   "goes out again every second until --timeout. tools/lcm/README.md.",
                   "  0  answered / accepted\n"
                   "  1  refused (the daemon's reason on stderr), no answer within --timeout, or LCM failed\n"
                   "  2  usage error\n");
  legd::cli::add_lcm_url(app, url);
  legd::cli::add_timeout(app, timeout, "how long to wait for the daemon's answer (default 2)");
  app.require_subcommand(1, 1);
  app.add_subcommand("list", "every parameter: name, current, default, min, max, unit, description")
      ->fallthrough();
  CLI::App* get = app.add_subcommand("get", "the value of one parameter")->fallthrough();
  get->add_option("NAME", name, "the parameter, e.g. controller/torso.kp_z")->required();
  CLI::App* set = app.add_subcommand("set", "change a parameter; prints the value in force afterwards")
                      ->fallthrough();
  set->add_option("NAME", name, "the parameter")->required();
  set->add_option("VALUE", value, "the new value (a finite number; the daemon checks its range)")
      ->required()
      ->check(legd::cli::real(-1e300, 1e300));
  legd::cli::add_footer(app, "Examples",
                        "  legd-tune list\n\n"
                        "  legd-tune set controller/torso.kp_z 1500\n");
  if (const auto status = legd::cli::parse(app, argc, argv)) return *status;
  const std::string command = app.get_subcommands().front()->get_name();
  if (command != "list" && name.empty()) throw legd::cli::UsageError("empty parameter name");

  const auto lcm = open_lcm(url);
  const std::int64_t request_id = fresh_request_id();
  ParamReplies replies(*lcm, request_id, command == "list");
  // LCM is UDP: a request (or its answer) can be lost, e.g. when a receiver's socket
  // buffer overflows under the telemetry stream. Without an answer the request goes out
  // again every second, same request id, fresh utime (a set of one value is idempotent).
  auto send = [&] {
    if (command == "set") {
      legd_msgs::param_set_t request{};
      request.request_id = request_id;
      request.name = name;
      request.value = value;
      request.utime = monotonic_us();  // last, as close to sending as possible
      publish_or_throw(*lcm, ch::kParamSet, request);
    } else {
      legd_msgs::param_get_t request{};
      request.request_id = request_id;
      request.name = name;
      request.utime = monotonic_us();
      publish_or_throw(*lcm, ch::kParamGet, request);
    }
  };
  const double deadline = monotonic_s() + timeout;
  bool complete = false;
  int sent = 0;
  while (!complete && !(replies.ack && !replies.ack->ok) && monotonic_s() < deadline && !stop_requested()) {
    send();
    ++sent;
    complete = handle_until(*lcm, std::min(deadline, monotonic_s() + kResendInterval),
                            [&] { return replies.complete() || (replies.ack && !replies.ack->ok); });
    complete = replies.complete();
  }
  const std::string what = command + (name.empty() ? "" : " " + name);
  if (!complete && !(replies.ack && !replies.ack->ok)) {
    std::string got = replies.ack ? "the ack came but no param_list_t" : "no param_ack_t";
    got += " (sent " + std::to_string(sent) + " times)";
    if (replies.undecodable > 0) got += ", " + std::to_string(replies.undecodable) + " undecodable";
    if (replies.late_refusals > 0) {
      got += ", " + std::to_string(replies.late_refusals) + " refused for arriving late (stale) or too early";
    }
    std::fprintf(stderr,
                 "legd-tune: no answer to %s (request_id %lld) within %g s: %s. Is legd running "
                 "and on %s?\n",
                 what.c_str(), static_cast<long long>(request_id), timeout, got.c_str(),
                 url.c_str());
    return legd::cli::kExitFailure;
  }
  const legd_msgs::param_ack_t& ack = *replies.ack;
  if (!ack.ok) {
    std::fprintf(stderr, "legd-tune: %s refused: %s\n", what.c_str(),
                 ack.reason.empty() ? "(no reason given)" : ack.reason.c_str());
    if (command == "set")
      std::printf("%s = %s (unchanged)\n", name.c_str(), number(ack.value).c_str());
    return legd::cli::kExitFailure;
  }
  if (command == "list") {
    print_table(*replies.list);
  } else {
    std::printf("%s = %s%s\n", name.c_str(), number(ack.value).c_str(),
                command == "set" ? " (accepted)" : "");
  }
  return legd::cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return legd::cli::run("legd-tune", [&] { return run(argc, argv); });
}
