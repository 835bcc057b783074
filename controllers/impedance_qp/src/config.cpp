#include "legd/impedance_qp/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string_view>

namespace legd::impedance_qp {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& key, const std::string& reason) const {
    std::string where = file_;
    if (!mark.is_null()) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    throw std::runtime_error(where + ": " + key + ": " + reason);
  }

  void only(const YAML::Node& map, const std::string& prefix, std::initializer_list<std::string_view> keys) const {
    if (!map.IsMap()) fail(map.Mark(), prefix.empty() ? "(top level)" : prefix, "expected a map");
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      bool known = false;
      std::string list;
      for (std::string_view c : keys) {
        known = known || k == c;
        list += (list.empty() ? "" : ", ") + std::string(c);
      }
      if (!known) fail(kv.first.Mark(), prefix.empty() ? k : prefix + "." + k, "unknown key (known: " + list + ")");
    }
  }

  double number(const YAML::Node& n, const std::string& key, double lo, double hi, const char* unit) const {
    if (!n.IsScalar()) fail(n.Mark(), key, "expected a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::BadConversion&) {
      fail(n.Mark(), key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n.Mark(), key, num(v) + " is out of range [" + num(lo) + ", " + num(hi) + "] " + unit);
    return v;
  }

  void opt(const YAML::Node& map, const char* name, const std::string& prefix, double& out, double lo,
           double hi, const char* unit) const {
    if (const YAML::Node n = map[name]) out = number(n, prefix + "." + name, lo, hi, unit);
  }

  void opt_int(const YAML::Node& map, const char* name, const std::string& prefix, int& out, int lo, int hi,
               const char* unit) const {
    if (const YAML::Node n = map[name]) {
      const double v = number(n, prefix + "." + name, lo, hi, unit);
      if (v != std::floor(v)) fail(n.Mark(), prefix + "." + name, "expected a whole number");
      out = static_cast<int>(v);
    }
  }

  void opt_bool(const YAML::Node& map, const char* name, const std::string& prefix, bool& out) const {
    if (const YAML::Node n = map[name]) {
      try {
        out = n.as<bool>();
      } catch (const YAML::BadConversion&) {
        fail(n.Mark(), prefix + "." + name, "expected true or false");
      }
    }
  }

  template <int N>
  void opt_vec(const YAML::Node& map, const char* name, const std::string& prefix,
               Eigen::Matrix<double, N, 1>& out, double lo, double hi, const char* unit) const {
    const YAML::Node n = map[name];
    if (!n) return;
    const std::string key = prefix + "." + name;
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N))
      fail(n.Mark(), key, "expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i)
      out[i] = number(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]", lo, hi, unit);
  }

 private:
  std::string file_;
};

}  // namespace

PluginConfig load_config(const std::string& path) {
  PluginConfig c;
  if (path.empty()) return c;
  YAML::Node root;
  Reader r(path);
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot open the file");
  } catch (const YAML::ParserException& e) {
    r.fail(e.mark, "(syntax)", e.msg);
  }
  if (root.IsNull()) return c;
  r.only(root, "", {"torso", "swing", "contact", "qp", "compensation", "gait", "terrain"});
  ControllerSettings& s = c.controller;
  locomotion::WalkSettings& g = c.gait;
  if (const YAML::Node n = root["torso"]) {
    r.only(n, "torso", {"stiffness", "damping", "height"});
    r.opt_vec<6>(n, "stiffness", "torso", s.torso_stiffness, 0.0, 1e5, "[N/m x3, Nm/rad x3]");
    r.opt_vec<6>(n, "damping", "torso", s.torso_damping, 0.0, 1e4, "[N s/m x3, Nm s/rad x3]");
    r.opt(n, "height", "torso", g.torso_height, 0.2, 0.7, "m");
  }
  if (const YAML::Node n = root["swing"]) {
    r.only(n, "swing", {"stiffness", "damping"});
    r.opt_vec<3>(n, "stiffness", "swing", s.swing_stiffness, 0.0, 1e4, "N/m");
    r.opt_vec<3>(n, "damping", "swing", s.swing_damping, 0.0, 1e3, "N s/m");
  }
  if (const YAML::Node n = root["contact"]) {
    r.only(n, "contact", {"mu", "normal", "min_normal_force", "inscribed_pyramid", "foot_radius",
                          "foot_sphere_offset", "friction_reserve", "hold_stiffness"});
    r.opt(n, "mu", "contact", s.qp.mu, 0.01, 2.0, "");
    r.opt_vec<3>(n, "normal", "contact", s.qp.normal, -1.0, 1.0, "(world, unit)");
    if (n["normal"] && (s.qp.normal.norm() < 0.5 || s.qp.normal.z() <= 0.0))
      r.fail(n["normal"].Mark(), "contact.normal", "must be a unit-length vector with positive z");
    s.qp.normal.normalize();
    r.opt(n, "min_normal_force", "contact", s.qp.min_normal_force, 0.0, 200.0, "N");
    r.opt_bool(n, "inscribed_pyramid", "contact", s.qp.inscribed_pyramid);
    r.opt(n, "friction_reserve", "contact", s.qp.friction_reserve, 0.0, 200.0, "N");
    r.opt(n, "hold_stiffness", "contact", s.qp.hold_stiffness, 0.0, 1e5, "N/m");
    r.opt(n, "foot_radius", "contact", s.foot_radius, 0.0, 0.1, "m");
    r.opt(n, "foot_sphere_offset", "contact", s.foot_sphere_offset, -0.1, 0.1, "m");
  }
  if (const YAML::Node n = root["qp"]) {
    r.only(n, "qp", {"regularization", "tangential_weight", "swing_null_space", "torque_limit", "lambda_damping"});
    r.opt(n, "regularization", "qp", s.qp.regularization, 1e-9, 1.0, "");
    r.opt(n, "tangential_weight", "qp", s.qp.tangential_weight, 0.0, 10.0, "Nm^2/N^2");
    r.opt_bool(n, "swing_null_space", "qp", s.swing_null_space);
    double limit = s.qp.torque_limit[0];
    r.opt(n, "torque_limit", "qp", limit, 0.1, 200.0, "Nm");
    s.qp.torque_limit.setConstant(limit);
    r.opt(n, "lambda_damping", "qp", s.lambda_damping, 0.0, 0.1, "");
  }
  bool latch_window_set = false;  // default: one gait cycle (set after the gait section)
  if (const YAML::Node n = root["compensation"]) {
    r.only(n, "compensation", {"enabled", "time_constant", "ramp", "latch_window", "latch_window_stand", "relatch",
                               "relatch_delay"});
    r.opt_bool(n, "enabled", "compensation", s.compensation);
    r.opt(n, "time_constant", "compensation", s.estimate_time_constant, 0.0, 10.0, "s");
    r.opt(n, "ramp", "compensation", s.compensation_ramp, 0.0, 10.0, "s");
    latch_window_set = static_cast<bool>(n["latch_window"]);
    r.opt(n, "latch_window", "compensation", s.latch_window, 0.0, 20.0, "s");
    r.opt(n, "latch_window_stand", "compensation", s.latch_window_stand, 0.0, 20.0, "s");
    r.opt_int(n, "relatch", "compensation", s.relatch, 0, 10, "(count)");
    r.opt(n, "relatch_delay", "compensation", s.relatch_delay, 0.0, 20.0, "s");
  }
  if (const YAML::Node n = root["gait"]) {
    r.only(n, "gait", {"period", "min_period", "stride", "stride_lateral", "four_feet_fraction", "step_height", "zmp_margin",
                       "zmp_lead", "zmp_delay", "min_margin", "capture_margin", "emergency_margin", "plan_follow", "com_height",
                       "start_time", "preview", "capture_gain", "max_correction", "retarget_until", "max_lead",
                       "touchdown_after", "reach_depth", "reach_speed", "land_time", "contact_loss_ticks",
                       "foot_offset", "order", "square_up_threshold", "envelope", "zmp_about_reference",
                       "zmp_smoothing", "lift_zmp_margin", "plan_tolerance", "hold_dwell", "max_sag", "capture_deadband",
                       "touchdown_depth", "touchdown_margin", "loss_distance", "touchdown_height", "blocked_gap",
                       "touchdown_speed", "unload_time", "load_time", "approach_height", "approach_speed"});
    r.opt(n, "period", "gait", g.period, 0.4, 20.0, "s");
    r.opt(n, "min_period", "gait", g.min_period, 0.4, 20.0, "s");
    if (g.min_period > g.period) r.fail(n.Mark(), "gait.min_period", "must not exceed gait.period");
    r.opt(n, "stride", "gait", g.stride, 0.01, 1.0, "m");
    r.opt(n, "stride_lateral", "gait", g.stride_lateral, 0.01, 1.0, "m");
    r.opt(n, "four_feet_fraction", "gait", g.four_feet_fraction, 0.05, 0.9, "");
    r.opt(n, "step_height", "gait", g.step_height, 0.0, 0.25, "m");
    r.opt(n, "zmp_margin", "gait", g.zmp_margin, 0.0, 0.2, "m");
    r.opt(n, "zmp_lead", "gait", g.zmp_lead, 0.0, 0.9, "");
    r.opt(n, "zmp_delay", "gait", g.zmp_delay, 0.0, 0.9, "");
    if (g.zmp_lead + g.zmp_delay > 0.95) r.fail(n.Mark(), "gait.zmp_delay", "zmp_lead + zmp_delay must be at most 0.95");
    r.opt_bool(n, "zmp_about_reference", "gait", g.zmp_about_reference);
    r.opt_int(n, "zmp_smoothing", "gait", g.zmp_smoothing, 0, 10, "passes");
    r.opt(n, "lift_zmp_margin", "gait", g.lift_zmp_margin, -0.2, 0.2, "m");
    r.opt(n, "plan_tolerance", "gait", g.plan_tolerance, 0.0, 0.2, "m");
    r.opt(n, "hold_dwell", "gait", g.hold_dwell, 0.0, 2.0, "s");
    r.opt(n, "max_sag", "gait", g.max_sag, 0.0, 0.5, "m");
    r.opt(n, "capture_deadband", "gait", g.capture_deadband, 0.0, 0.5, "m");
    r.opt(n, "touchdown_depth", "gait", g.touchdown_depth, 0.0, 0.1, "m");
    r.opt(n, "touchdown_margin", "gait", g.touchdown_margin, 0.0, 1.0, "s");
    r.opt(n, "loss_distance", "gait", g.loss_distance, 0.0, 0.5, "m");
    r.opt(n, "touchdown_height", "gait", g.touchdown_height, 0.0, 0.2, "m");
    r.opt(n, "blocked_gap", "gait", g.blocked_gap, 0.001, 0.1, "m");
    r.opt(n, "touchdown_speed", "gait", g.touchdown_speed, 0.01, 2.0, "m/s");
    r.opt(n, "unload_time", "gait", g.unload_time, 0.0, 1.0, "s");
    r.opt(n, "load_time", "gait", g.load_time, 0.0, 1.0, "s");
    r.opt(n, "approach_height", "gait", g.approach_height, 0.0, 0.1, "m");
    r.opt(n, "approach_speed", "gait", g.approach_speed, 0.0, 2.0, "m/s");
    r.opt(n, "min_margin", "gait", g.min_margin, -0.2, 0.2, "m");
    r.opt(n, "capture_margin", "gait", g.capture_margin, -0.5, 0.2, "m");
    r.opt(n, "emergency_margin", "gait", g.emergency_margin, 0.0, 0.5, "m");
    r.opt(n, "plan_follow", "gait", g.plan_follow, 0.01, 1.0, "m");
    r.opt(n, "com_height", "gait", g.com_height, 0.1, 1.0, "m");
    r.opt(n, "start_time", "gait", g.start_time, 0.0, 5.0, "s");
    if (const YAML::Node p = n["preview"]) {
      r.only(p, "gait.preview", {"dt", "horizon", "q", "r"});
      r.opt(p, "dt", "gait.preview", g.preview.dt, 0.0025, 0.1, "s");
      r.opt(p, "horizon", "gait.preview", g.preview.horizon, 0.1, 4.0, "s");
      r.opt(p, "q", "gait.preview", g.preview.q, 1e-6, 1e6, "1/m^2");
      r.opt(p, "r", "gait.preview", g.preview.r, 1e-12, 1.0, "s^6/m^2");
      if (g.preview.horizon / g.preview.dt > 1024.0)
        r.fail(p.Mark(), "gait.preview", "horizon / dt must be at most 1024 steps");
    }
    r.opt(n, "capture_gain", "gait", g.capture_gain, 0.0, 5.0, "");
    r.opt(n, "max_correction", "gait", g.max_correction, 0.0, 0.5, "m");
    r.opt(n, "retarget_until", "gait", g.retarget_until, 0.0, 1.0, "");
    r.opt(n, "max_lead", "gait", g.max_lead, 0.0, 1.0, "m");
    r.opt(n, "touchdown_after", "gait", g.touchdown_after, 0.0, 1.0, "");
    r.opt(n, "reach_depth", "gait", g.reach_depth, 0.0, 0.3, "m");
    r.opt(n, "reach_speed", "gait", g.reach_speed, 0.01, 2.0, "m/s");
    r.opt(n, "land_time", "gait", g.land_time, 0.02, 1.0, "s");
    r.opt_int(n, "contact_loss_ticks", "gait", g.contact_loss_ticks, 1, 400, "ticks");
    r.opt(n, "square_up_threshold", "gait", g.square_up_threshold, 0.0, 1.0, "m");
    Eigen::Vector2d off(g.foot_offset[0], g.foot_offset[1]);
    r.opt_vec<2>(n, "foot_offset", "gait", off, 0.05, 1.0, "m");
    g.foot_offset = {off[0], off[1]};
    if (const YAML::Node e = n["envelope"]) {
      r.only(e, "gait.envelope", {"vx_forward", "vx_backward", "vy", "yaw_rate"});
      r.opt(e, "vx_forward", "gait.envelope", g.vx_forward, 0.01, 2.0, "m/s");
      r.opt(e, "vx_backward", "gait.envelope", g.vx_backward, 0.01, 2.0, "m/s");
      r.opt(e, "vy", "gait.envelope", g.vy, 0.01, 2.0, "m/s");
      r.opt(e, "yaw_rate", "gait.envelope", g.yaw_rate, 0.01, 3.0, "rad/s");
    }
    if (const YAML::Node o = n["order"]) {
      static constexpr const char* names[kFeet] = {"LF", "RF", "LH", "RH"};
      if (!o.IsSequence() || o.size() != 4) r.fail(o.Mark(), "gait.order", "expected 4 legs, e.g. [LH, LF, RH, RF]");
      unsigned seen = 0;
      for (std::size_t i = 0; i < 4; ++i) {
        const std::string leg = o[i].IsScalar() ? o[i].Scalar() : "";
        int f = -1;
        for (int k = 0; k < kFeet; ++k)
          if (leg == names[k]) f = k;
        if (f < 0 || (seen & (1u << f)) != 0)
          r.fail(o[i].Mark(), "gait.order[" + std::to_string(i) + "]", "expected each of LF, RF, LH, RH once");
        seen |= 1u << f;
        g.order[i] = f;
      }
    }
  }
  c.ground.normal = s.qp.normal;
  if (const YAML::Node n = root["terrain"]) {
    r.only(n, "terrain", {"torso_alignment", "com_shift", "shift_time"});
    r.opt(n, "shift_time", "terrain", c.ground.shift_time, 0.0, 20.0, "s");
    r.opt(n, "torso_alignment", "terrain", c.ground.torso_alignment, 0.0, 1.0, "(of the slope)");
    r.opt(n, "com_shift", "terrain", c.ground.com_shift, 0.0, 1.0, "");
  }
  if (!latch_window_set) s.latch_window = g.period;  // compensation: one gait cycle
  return c;
}

}  // namespace legd::impedance_qp
