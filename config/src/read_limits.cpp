#include "sections.hpp"

#include "urdf_check.hpp"

#include <chrono>
#include <string>

namespace legd::config::detail {
namespace {

double positive(const Value& v, double hi) {
  const double x = v.as_double(0.0, hi);
  if (x <= 0.0) {
    v.fail("must be positive");
  }
  return x;
}

// ---- drives ----------------------------------------------------------------------------

// Reads a `limits` map into `out`, recording where each value came from. Unless
// `all_required` (the defaults), every key is optional and keeps what `out` holds.
void read_limits(const Value& v, JointLimits& out, Sources::Limits& where, bool all_required) {
  v.read_map([&](MapReader& m) {
    auto get = [&](std::string_view key) {
      return all_required ? std::optional<Value>(m.required(key)) : m.optional(key);
    };
    if (auto t = get("torque")) {
      out.torque = positive(*t, 1000.0);
      where.torque = *t;
    }
    if (auto w = get("velocity")) {
      out.velocity = positive(*w, 1000.0);
      where.velocity = *w;
    }
    if (auto p = get("position")) {
      p->read_map([&](MapReader& pm) {
        const Value lo = pm.required("lower");
        const Value hi = pm.required("upper");
        out.position_lower = lo.as_double(-1000.0, 1000.0);
        out.position_upper = hi.as_double(-1000.0, 1000.0);
        if (out.position_lower >= out.position_upper) {
          hi.fail("upper must be greater than lower");
        }
        where.lower = lo;
        where.upper = hi;
      });
    }
  });
}

}  // namespace

void read_drives(const Value& v, Config& cfg, Sources& src) {
  const std::size_t n = cfg.num_joints();
  v.read_map([&](MapReader& m) {
    JointLimits defaults;
    Sources::Limits where{v, v, v, v};
    read_limits(m.required("limits"), defaults, where, true);
    cfg.drives.limits.assign(n, defaults);
    src.limits.assign(n, where);
    if (auto overrides = m.optional("joints")) {
      overrides->read_map([&](MapReader& om) {
        for (const auto& e : om.entries()) {
          const auto index = cfg.joint_index(e.name);
          if (!index) {
            e.key.fail("joint '" + e.name + "' is not in robot.joint_order");
          }
          read_limits(e.value, cfg.drives.limits[*index], src.limits[*index], false);
        }
      });
    }

    const Value watchdog = m.required("watchdog_timeout_ms");
    cfg.drives.watchdog_timeout = std::chrono::milliseconds(watchdog.as_int(1, 1000));
    if (cfg.drives.watchdog_timeout < 2 * cfg.loop.period()) {
      const double two_ticks_ms = 2.0 * static_cast<double>(cfg.loop.period().count()) / 1e6;
      watchdog.fail("must be at least two tick periods (" + format_number(two_ticks_ms) +
                    " ms at " + std::to_string(cfg.loop.rate_hz) + " Hz)");
    }
    cfg.drives.torque_rate_limit = positive(m.required("torque_rate_limit"), 1.0e6);
  });
}

// ---- the URDF against the YAML ---------------------------------------------------------

void check_urdf(const Value& urdf_key, const Config& cfg, const Sources& src) {
  const UrdfFacts urdf = read_urdf(cfg.robot.urdf, urdf_key);
  const std::string in_urdf = "the URDF '" + cfg.robot.urdf.string() + "'";

  for (std::size_t i = 0; i < cfg.num_joints(); ++i) {
    const std::string& name = cfg.robot.joint_order[i];
    const auto it = urdf.joints.find(name);
    if (it == urdf.joints.end()) {
      src.joint_order[i].fail("joint '" + name + "' is not in " + in_urdf);
    }
    const UrdfJoint& j = it->second;
    if (j.type != "revolute" && j.type != "continuous") {
      src.joint_order[i].fail("joint '" + name + "' is " + j.type + " in " + in_urdf +
                              ": expected revolute or continuous");
    }
    const JointLimits& lim = cfg.drives.limits[i];
    const Sources::Limits& at = src.limits[i];
    const auto num = format_number;
    if (j.effort > 0.0 && lim.torque > j.effort) {
      at.torque.fail(num(lim.torque) + " Nm for joint " + name + " exceeds the effort limit " +
                     num(j.effort) + " Nm of " + in_urdf);
    }
    if (j.velocity > 0.0 && lim.velocity > j.velocity) {
      at.velocity.fail(num(lim.velocity) + " rad/s for joint " + name +
                       " exceeds the velocity limit " + num(j.velocity) + " rad/s of " +
                       in_urdf);
    }
    if (j.type == "revolute") {
      if (lim.position_lower < j.lower) {
        at.lower.fail(num(lim.position_lower) + " rad for joint " + name +
                      " is below the lower limit " + num(j.lower) + " rad of " + in_urdf);
      }
      if (lim.position_upper > j.upper) {
        at.upper.fail(num(lim.position_upper) + " rad for joint " + name +
                      " is above the upper limit " + num(j.upper) + " rad of " + in_urdf);
      }
    }
  }
  for (const auto& [name, j] : urdf.joints) {
    if (j.movable && !cfg.joint_index(name)) {
      src.joint_order.front().fail("the " + j.type + " joint '" + name + "' of " + in_urdf +
                                   " is not in robot.joint_order");
    }
  }
}

}  // namespace legd::config::detail
