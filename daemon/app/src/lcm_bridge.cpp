#include "legd/daemon/app/lcm_bridge.hpp"

#include <dirent.h>
#include <linux/filter.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>

#include <cerrno>
#include <cstdlib>
#include <system_error>

#include <algorithm>
#include <chrono>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <legd_msgs/param_ack_t.hpp>
#include <legd_msgs/param_list_t.hpp>
#include <legd_msgs/robot_info_t.hpp>
#include <stdexcept>

#include "legd/common/logging.hpp"
#include "legd/config/config.hpp"
#include "legd/daemon/app/log_limiter.hpp"
#include "legd/daemon/app/telemetry.hpp"
#include "legd/lcm/defaults.hpp"

namespace legd::daemon {

namespace ch = legd::msgs::channel;

namespace {
// LCM 1.3's raw subscription takes a member function; this forwards to a lambda.
struct RawHandler {
  std::function<void(const lcm::ReceiveBuffer*, const std::string&)> f;
  void handle(const lcm::ReceiveBuffer* buf, const std::string& channel) { f(buf, channel); }
};
}  // namespace

void accept_only_loopback_sources(int fd) {
  // Classic BPF on the UDP socket: keep what arrived on lo. A process of this host that
  // sends to the group routed on lo (the set-up legd needs anyway) reaches us through lo,
  // with the source address the kernel picked (0.0.0.0 in a namespace with only lo, or
  // another of this host's addresses); anything from another host arrives on its own
  // interface, whatever the source says.
  const unsigned lo = ::if_nametoindex("lo");
  if (lo == 0) throw std::system_error(errno, std::generic_category(), "legd: if_nametoindex(lo)");
  sock_filter code[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, static_cast<std::uint32_t>(SKF_AD_OFF + SKF_AD_IFINDEX)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, lo, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, 0xffffffffU),  // arrived on lo: keep
      BPF_STMT(BPF_RET | BPF_K, 0),            // anywhere else: drop
  };
  sock_fprog prog{static_cast<unsigned short>(sizeof code / sizeof code[0]), code};
  if (::setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof prog) != 0) {
    throw std::system_error(errno, std::generic_category(), "legd: LCM receive socket: SO_ATTACH_FILTER");
  }
}

namespace {
// Every UDP socket of this process bound to `port` (from /proc/self/fd).
std::vector<int> udp_sockets_on(int port) {
  std::vector<int> out;
  DIR* d = ::opendir("/proc/self/fd");
  if (d == nullptr) return out;
  while (const dirent* e = ::readdir(d)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0' || fd == ::dirfd(d)) continue;
    int type = 0;
    socklen_t len = sizeof type;
    if (::getsockopt(static_cast<int>(fd), SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in a{};
    socklen_t alen = sizeof a;
    if (::getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&a), &alen) != 0) continue;
    if (a.sin_family == AF_INET && ntohs(a.sin_port) == port) out.push_back(static_cast<int>(fd));
  }
  ::closedir(d);
  return out;
}
}  // namespace

int restrict_lcm_to_this_host(lcm::LCM& lcm, int port) {
  const std::vector<int> before = udp_sockets_on(port);
  (void)lcm.getFileno();  // sets up LCM's receive side: its socket appears now
  int n = 0;
  for (int fd : udp_sockets_on(port)) {
    if (std::find(before.begin(), before.end(), fd) != before.end()) continue;
    accept_only_loopback_sources(fd);
    ++n;
  }
  if (n == 0) {
    throw std::runtime_error("legd: cannot find LCM's receive socket on port " + std::to_string(port) +
                             " to take commands from this host only (set lcm.remote_commands: true to "
                             "accept them from anywhere)");
  }
  return n;
}

struct LcmBridge::Impl {
  Impl(const config::Config& c) : url(c.lcm.url), rx(c.lcm.url), tx(c.lcm.url) {
    if (!rx.good() || !tx.good()) {
      throw std::runtime_error("legd: cannot initialise LCM with '" + c.lcm.url +
                               "' (is a multicast route on lo set up? see tools/netns-run)");
    }
    // Who may command: this host only, unless the config says otherwise (udpm only; the
    // other providers do not take datagrams from anywhere).
    if (!c.lcm.remote_commands && c.lcm.url.rfind("udpm://", 0) == 0) {
      const auto colon = c.lcm.url.find(':', 7);
      const int port = colon == std::string::npos ? 7667 : std::atoi(c.lcm.url.c_str() + colon + 1);
      (void)restrict_lcm_to_this_host(rx, port);
    }
    auto dec = [&](const char* channel) {
      const auto it = c.lcm.decimation.find(channel);
      return it == c.lcm.decimation.end() ? 1 : it->second;
    };
    state_every = dec(ch::kState);
    command_every = dec(ch::kCommand);
    status_every = dec(ch::kStatus);
    period_us = static_cast<double>(c.loop.period().count()) * 1e-3;
    stale_after = static_cast<std::uint32_t>(c.daemon.max_reply_age_ticks);
    limits.max_age_us = c.daemon.requests.max_age.count();
    limits.max_future_us = c.daemon.requests.max_future.count();
    limits.max_vx = c.daemon.requests.max_vx;
    limits.max_vy = c.daemon.requests.max_vy;
    limits.max_yaw_rate = c.daemon.requests.max_yaw_rate;
    for (const auto& b : c.can.buses) bus_names.push_back(b.name);
    info.robot_name = c.robot.urdf.stem().string();
    info.num_joints = static_cast<std::int32_t>(c.num_joints());
    info.joint_names = c.robot.joint_order;
    const char* feet[4] = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
    for (int f = 0; f < 4; ++f) info.foot_names[f] = feet[f];
  }
  std::string url;
  lcm::LCM rx;  // receive thread only
  lcm::LCM tx;  // telemetry thread only
  int state_every = 1, command_every = 1, status_every = 1;
  double period_us = 2500.0;
  std::uint32_t stale_after = 2;
  IntakeLimits limits;
  legd_msgs::robot_info_t info;
  std::vector<double> values;            // current value of each table entry (telemetry thread)
  std::vector<std::int64_t> value_utime;  // when it came into force
  std::mutex events_mutex;               // receive thread -> telemetry thread
  std::deque<legd_msgs::event_t> intake_events;  // also post_event's
  std::string controller_name;                    // set_controller_name -> info
  std::int64_t event_sequence = 0;
  std::uint64_t events_dropped_seen = 0;
  std::uint64_t last_tick = 0;
  std::int64_t last_utime = 0;
  std::int64_t next_slow_us = 0;
  LogLimiter log_limiter;  // telemetry thread: event lines per source
  std::vector<std::string> bus_names;
};

std::int64_t LcmBridge::now_us() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
}

LcmBridge::LcmBridge(DaemonCore& core, const config::Config& config)
    : core_(core), impl_(std::make_unique<Impl>(config)) {
  impl_->info.controller_name = core.controller_name();
  const auto n = core.params().all().size();
  impl_->values.resize(n);
  impl_->value_utime.assign(n, now_us());
  for (std::size_t i = 0; i < n; ++i) impl_->values[i] = core.param_initial(i);
}

LcmBridge::~LcmBridge() { stop(); }

void LcmBridge::post_event(std::int8_t severity, std::int32_t code, const std::string& source,
                           const std::string& text) {
  legd_msgs::event_t e;
  e.utime = now_us();
  e.severity = severity;
  e.code = code;
  e.source = source;
  e.text = text;
  const std::lock_guard<std::mutex> lock(impl_->events_mutex);
  impl_->intake_events.push_back(std::move(e));
}

void LcmBridge::set_controller_name(const std::string& name) {
  const std::lock_guard<std::mutex> lock(impl_->events_mutex);
  impl_->controller_name = name;
}

void LcmBridge::start() {
  stop_ = false;
  rx_ = std::thread([this] { receive_loop(); });
  tx_ = std::thread([this] { telemetry_loop(); });
}

void LcmBridge::stop() {
  stop_ = true;
  if (rx_.joinable()) rx_.join();
  if (tx_.joinable()) tx_.join();
}

void LcmBridge::receive_loop() {
  Impl& m = *impl_;
  const ParamTable& table = core_.params();
  auto refuse_ack = [&](const IntakeResult& r) {
    double value = 0.0;
    if (const ParamSpec* p = table.find(r.name)) {
      const auto all = table.all();
      value = m.values[static_cast<std::size_t>(p - all.data())];  // racy read of a double: telemetry only
    }
    legd_msgs::param_ack_t ack = make_refusal_ack(r, now_us(), value);
    m.rx.publish(ch::kParamAck, &ack);
  };
  auto on_mode = [&](const lcm::ReceiveBuffer* buf, const std::string&) {
    IntakeResult r = intake_mode_command(buf->data, buf->data_size, now_us(), m.limits);
    if (submit(r, core_.intake())) {
      ++counters_.requests_accepted;
      return;
    }
    ++counters_.requests_refused;
    legd_msgs::event_t e;
    e.utime = now_us();
    e.severity = legd_msgs::event_t::SEVERITY_WARNING;
    e.code = intake_event_code(r.refusal);
    e.source = "daemon/lcm";
    e.text = "mode command " + std::to_string(r.request_id) + " refused: " + r.reason;
    const std::lock_guard<std::mutex> lock(m.events_mutex);
    m.intake_events.push_back(std::move(e));
  };
  auto on_set = [&](const lcm::ReceiveBuffer* buf, const std::string&) {
    IntakeResult r = intake_param_set(buf->data, buf->data_size, now_us(), m.limits, table);
    if (submit(r, core_.intake())) {
      ++counters_.requests_accepted;
    } else {
      ++counters_.requests_refused;
      refuse_ack(r);
    }
  };
  auto on_get = [&](const lcm::ReceiveBuffer* buf, const std::string&) {
    IntakeResult r = intake_param_get(buf->data, buf->data_size, now_us(), m.limits, table);
    if (submit(r, core_.intake())) {
      ++counters_.requests_accepted;
    } else {
      ++counters_.requests_refused;
      refuse_ack(r);
    }
  };
  RawHandler h_mode{on_mode}, h_set{on_set}, h_get{on_get};
  m.rx.subscribe(ch::kMode, &RawHandler::handle, &h_mode);
  m.rx.subscribe(ch::kParamSet, &RawHandler::handle, &h_set);
  m.rx.subscribe(ch::kParamGet, &RawHandler::handle, &h_get);
  while (!stop_.load(std::memory_order_relaxed)) {
    if (m.rx.handleTimeout(50) < 0) {
      legd::logger("lcm")->error("LCM receive failed; retrying");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
}

void LcmBridge::drain_once() {
  Impl& m = *impl_;
  auto publish = [&](const char* channel, const auto& msg) {
    if (m.tx.publish(channel, &msg) == 0) {
      ++counters_.published;
    } else {
      ++counters_.publish_failures;
    }
  };
  TelemetryRecord r;
  while (core_.telemetry().try_pop(r)) {
    m.last_tick = r.tick;
    m.last_utime = r.utime_us;
    counters_.last_tick.store(r.tick, std::memory_order_relaxed);
    if (r.tick % static_cast<std::uint64_t>(m.state_every) == 0)
      publish(ch::kState, to_robot_state(r, m.period_us, m.stale_after));
    if (r.tick % static_cast<std::uint64_t>(m.command_every) == 0) publish(ch::kCommand, to_joint_command(r));
    if (r.controller_ran && r.tick % static_cast<std::uint64_t>(m.status_every) == 0)
      publish(ch::kStatus, to_controller_status(r));
    if (r.tick % 40 == 0) publish(ch::kCanHealth, to_can_health(r, m.bus_names));  // 10 Hz at 400 Hz
    if (r.events_dropped > m.events_dropped_seen) {  // keep sequence gaps honest
      m.event_sequence += static_cast<std::int64_t>(r.events_dropped - m.events_dropped_seen);
      m.events_dropped_seen = r.events_dropped;
    }
  }
  // Every event also goes to the log (the journal under systemd): LCM is best effort.
  // At most 5 lines a second per source; the rest are counted and said to be suppressed.
  auto log_event = [&m](const legd_msgs::event_t& ev) {
    const auto level = ev.severity >= legd_msgs::event_t::SEVERITY_ERROR     ? spdlog::level::err
                       : ev.severity == legd_msgs::event_t::SEVERITY_WARNING ? spdlog::level::warn
                                                                              : spdlog::level::info;
    std::uint64_t suppressed = 0;
    if (!m.log_limiter.allow(ev.source, LogLimiter::Clock::now(), suppressed)) return;
    auto log = legd::logger("event");
    if (suppressed != 0) log->warn("{}: {} similar messages suppressed", ev.source, suppressed);
    log->log(level, "{} {}: {}", ev.code, ev.source, ev.text);
  };
  EventRecord e;
  while (core_.events().try_pop(e)) {
    const double ticks_ago = static_cast<double>(m.last_tick) - static_cast<double>(e.tick);
    const auto utime = m.last_utime - static_cast<std::int64_t>(ticks_ago * m.period_us);
    const legd_msgs::event_t ev = to_event(e, utime, m.event_sequence++);
    publish(ch::kEvent, ev);
    log_event(ev);
    ++counters_.events_published;
  }
  {
    std::deque<legd_msgs::event_t> pending;
    {
      const std::lock_guard<std::mutex> lock(m.events_mutex);
      pending.swap(m.intake_events);
      if (!m.controller_name.empty()) m.info.controller_name = std::move(m.controller_name);
      m.controller_name.clear();
    }
    for (auto& ev : pending) {
      ev.sequence = m.event_sequence++;
      publish(ch::kEvent, ev);
      log_event(ev);
      ++counters_.events_published;
    }
  }
  const auto specs = core_.params().all();
  auto param_list = [&]() {
    legd_msgs::param_list_t list;
    list.utime = now_us();
    std::vector<std::size_t> order(specs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return specs[a].name < specs[b].name; });
    for (std::size_t i : order) {
      legd_msgs::param_desc_t d;
      d.utime = m.value_utime[i];
      d.name = specs[i].name;
      d.unit = specs[i].unit.empty() ? "-" : specs[i].unit;
      d.description = core_.param_description(i).empty() ? "-" : core_.param_description(i);
      d.min_value = specs[i].min;
      d.max_value = specs[i].max;
      d.default_value = core_.param_default(i);
      d.current_value = m.values[i];
      list.params.push_back(std::move(d));
    }
    list.num_params = static_cast<std::int32_t>(list.params.size());
    publish(ch::kParamList, list);
  };
  AckRecord a;
  bool republish = false;
  while (core_.acks().try_pop(a)) {
    if (a.refresh) {  // a controller switch: the new instance's values, no request to answer
      if (a.ok && a.table_index < specs.size()) {
        m.values[a.table_index] = a.value;
        m.value_utime[a.table_index] = a.utime_us;
      }
      republish = true;
      continue;
    }
    legd_msgs::param_ack_t ack;
    ack.utime = a.utime_us;
    ack.request_id = a.request_id;
    ack.request_utime = a.request_utime;
    ack.ok = a.ok;
    if (a.all_params) {
      ack.name = "";
      ack.value = 0.0;
      republish = true;
    } else if (a.table_index < specs.size()) {
      ack.name = specs[a.table_index].name;
      ack.value = a.value;
      if (a.ok) {
        m.values[a.table_index] = a.value;
        if (a.is_set) {
          m.value_utime[a.table_index] = a.utime_us;
          republish = true;
        }
      }
    }
    if (a.refused_in_state) {
      ack.reason = std::string("refused: parameter sets are not accepted in ") + state_name(a.state) +
                   " (only in IDLE, DAMPING, CONTROL)";
    } else if (!a.ok) {
      ack.reason = std::string("refused by its owner: ") + controller::status_name(a.status);
    }
    publish(ch::kParamAck, ack);
    if (a.ok && a.is_set) {  // parameter changes appear in telemetry as events
      legd_msgs::event_t ev;
      ev.utime = a.utime_us;
      ev.sequence = m.event_sequence++;
      ev.severity = legd_msgs::event_t::SEVERITY_INFO;
      ev.code = 500;
      ev.source = "daemon/params";
      ev.text = "parameter " + ack.name + " = " + std::to_string(a.value) + " (request " +
                std::to_string(a.request_id) + ")";
      publish(ch::kEvent, ev);
      log_event(ev);
      ++counters_.events_published;
    }
  }
  LoopTimingSummary t;
  while (core_.timing().try_pop(t)) publish(ch::kTiming, to_loop_timing(t, now_us()));
  const std::int64_t now = now_us();
  if (republish || now >= m.next_slow_us) {
    param_list();
  }
  if (now >= m.next_slow_us) {
    m.info.utime = now;
    publish(ch::kRobotInfo, m.info);
    m.next_slow_us = now + 1'000'000;
  }
}

void LcmBridge::telemetry_loop() {
  while (!stop_.load(std::memory_order_relaxed)) {
    drain_once();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  drain_once();  // what the last ticks left
  impl_->log_limiter.flush([](const std::string& source, std::uint64_t n) {
    legd::logger("event")->warn("{}: {} similar messages suppressed", source, n);
  });
}

}  // namespace legd::daemon
