#include "sections.hpp"

#include <algorithm>
#include <map>
#include <string>

namespace legd::config::detail {
namespace {

namespace fs = std::filesystem;

// The suffix of a joint name after its last '_' (LF_HFE -> HFE): the key of per-kind gains.
std::string joint_kind(const std::string& joint) {
  const auto pos = joint.rfind('_');
  return pos == std::string::npos ? joint : joint.substr(pos + 1);
}

// A plugin named without a directory is left for dlopen to search.
fs::path resolve_library(const fs::path& dir, const std::string& p) {
  return p.find('/') == std::string::npos ? fs::path(p) : resolve(dir, p);
}

// {HAA: x, HFE: y, KFE: z} -> one value per joint, by the joint's kind.
std::vector<double> read_per_kind(const Value& v, const Config& cfg, double hi) {
  std::vector<double> out(cfg.num_joints());
  v.read_map([&](MapReader& m) {
    std::map<std::string, double> by_kind;
    for (std::size_t i = 0; i < cfg.num_joints(); ++i) {
      const std::string kind = joint_kind(cfg.robot.joint_order[i]);
      auto it = by_kind.find(kind);
      if (it == by_kind.end()) {
        it = by_kind.emplace(kind, m.required(kind).as_double(0.0, hi)).first;
      }
      out[i] = it->second;
    }
  });
  return out;
}

}  // namespace

// ---- loop, controller, gains, lcm, logging --------------------------------------------

void read_loop(const Value& v, LoopConfig& loop) {
  v.read_map([&](MapReader& m) {
    loop.rate_hz = static_cast<int>(m.required("rate_hz").as_int(1, 10'000));
    loop.rt_priority = static_cast<int>(m.required("rt_priority").as_int(1, 99));
    m.required("cpu_affinity").read_list([&](const Value& item) {
      const int cpu = static_cast<int>(item.as_int(0, 1023));
      if (std::find(loop.cpu_affinity.begin(), loop.cpu_affinity.end(), cpu) !=
          loop.cpu_affinity.end()) {
        item.fail("cpu " + std::to_string(cpu) + " is listed twice");
      }
      loop.cpu_affinity.push_back(cpu);
    });
    if (auto d = m.optional("development_run")) {
      loop.development_run = d->as_bool();
    }
    loop.overrun_limit = static_cast<int>(m.required("overrun_limit").as_int(1, 100'000));
    const Value deadline = m.required("reply_deadline_us");
    loop.reply_deadline = std::chrono::microseconds(deadline.as_int(1, 1'000'000));
    if (loop.reply_deadline >= loop.period()) {
      deadline.fail(std::to_string(loop.reply_deadline.count()) +
                    " us is not within a tick (the period is " +
                    std::to_string(loop.period().count() / 1000) + " us at " +
                    std::to_string(loop.rate_hz) + " Hz)");
    }
  });
}

void read_controller(const Value& v, const fs::path& dir, ControllerConfig& c) {
  v.read_map([&](MapReader& m) {
    c.plugin = resolve_library(dir, m.required("plugin").as_string());
    if (auto f = m.optional("config")) {
      c.config = resolve(dir, f->as_string());
    }
    if (auto b = m.optional("update_budget_us")) {
      c.update_budget = std::chrono::microseconds(b->as_int(1, 1'000'000));
    }
  });
}

void read_gains(const Value& v, const Config& cfg, GainsConfig& g) {
  constexpr double kMaxKp = 1000.0;  // [Nm/rad]
  constexpr double kMaxKd = 100.0;   // [Nm s/rad]
  v.read_map([&](MapReader& m) {
    m.required("stand_up").read_map([&](MapReader& s) {
      g.stand_up.kp = read_per_kind(s.required("kp"), cfg, kMaxKp);
      g.stand_up.kd = read_per_kind(s.required("kd"), cfg, kMaxKd);
    });
    m.required("damping").read_map([&](MapReader& d) {
      g.damping.kp.assign(cfg.num_joints(), 0.0);
      g.damping.kd = read_per_kind(d.required("kd"), cfg, kMaxKd);
    });
  });
}

void read_lcm(const Value& v, LcmConfig& lcm) {
  v.read_map([&](MapReader& m) {
    const Value url = m.required("url");
    lcm.url = url.as_string();
    const auto scheme_end = lcm.url.find("://");
    const std::string scheme =
        scheme_end == std::string::npos ? std::string() : lcm.url.substr(0, scheme_end);
    if (scheme != "udpm" && scheme != "memq" && scheme != "file" && scheme != "tcpq") {
      url.fail("'" + lcm.url + "' is not an LCM URL (udpm://, memq://, file://, tcpq://)");
    }
    if (auto r = m.optional("remote_commands")) lcm.remote_commands = r->as_bool();
    if (auto channels = m.optional("channels")) {
      channels->read_map([&](MapReader& cm) {
        for (const auto& e : cm.entries()) {
          const bool ok = std::all_of(e.name.begin(), e.name.end(), [](char c) {
            return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                   c == '_' || c == '.' || c == '-';
          });
          if (!ok) {
            e.key.fail("'" + e.name + "' is not a channel name (letters, digits, _ . -)");
          }
          e.value.read_map([&](MapReader& c) {
            lcm.decimation[e.name] =
                static_cast<int>(c.required("decimation").as_int(1, 1'000'000));
          });
        }
      });
    }
  });
}

}  // namespace legd::config::detail
