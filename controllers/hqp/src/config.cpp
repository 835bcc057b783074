#include "legd/hqp/config.hpp"

#include <string_view>

#include "legd/config/yaml_reader.hpp"

namespace legd::hqp {

namespace {

using config::MapReader;
using config::Value;

template <int N>
void read_vector(MapReader& m, std::string_view key, Eigen::Matrix<double, N, 1>& out, double lo, double hi) {
  const auto v = m.optional(key);
  if (!v) return;
  if (v->list_size() != static_cast<std::size_t>(N)) v->fail("expected a list of " + std::to_string(N) + " numbers");
  int i = 0;
  v->read_list([&](const Value& item) { out[i++] = item.as_double(lo, hi); });
}

void read_number(MapReader& m, std::string_view key, double& out, double lo, double hi) {
  if (const auto v = m.optional(key)) out = v->as_double(lo, hi);
}

void read_bool(MapReader& m, std::string_view key, bool& out) {
  if (const auto v = m.optional(key)) out = v->as_bool();
}

// The walk's keys and ranges of impedance_qp.yaml that matter for a baseline comparison
// (timing, strides, balance margins, geometry, envelope); the rest keep the defaults that
// impedance_qp.yaml documents. A key of impedance_qp.yaml not read here is an error.
void read_gait(const Value& v, locomotion::WalkSettings& g) {
  v.read_map([&](MapReader& m) {
    read_number(m, "period", g.period, 0.4, 20.0);
    read_number(m, "min_period", g.min_period, 0.4, 20.0);
    read_number(m, "stride", g.stride, 0.01, 1.0);
    read_number(m, "stride_lateral", g.stride_lateral, 0.01, 1.0);
    read_number(m, "four_feet_fraction", g.four_feet_fraction, 0.05, 0.9);
    read_number(m, "step_height", g.step_height, 0.0, 0.25);
    read_number(m, "zmp_margin", g.zmp_margin, 0.0, 0.2);
    read_number(m, "min_margin", g.min_margin, -0.2, 0.2);
    read_number(m, "com_height", g.com_height, 0.1, 1.0);
    read_number(m, "square_up_threshold", g.square_up_threshold, 0.0, 1.0);
    if (const auto e = m.optional("envelope")) {
      e->read_map([&](MapReader& n) {
        read_number(n, "vx_forward", g.vx_forward, 0.01, 2.0);
        read_number(n, "vx_backward", g.vx_backward, 0.01, 2.0);
        read_number(n, "vy", g.vy, 0.01, 2.0);
        read_number(n, "yaw_rate", g.yaw_rate, 0.01, 3.0);
      });
    }
    Eigen::Vector2d off(g.foot_offset[0], g.foot_offset[1]);
    read_vector<2>(m, "foot_offset", off, 0.05, 1.0);
    g.foot_offset = {off[0], off[1]};
    if (const auto o = m.optional("order")) {
      if (o->list_size() != 4) o->fail("expected 4 legs, e.g. [LH, LF, RH, RF]");
      unsigned seen = 0;
      std::size_t i = 0;
      o->read_list([&](const Value& item) {
        const std::string leg = item.as_choice({"LF", "RF", "LH", "RH"});
        const int f = leg == "LF" ? 0 : leg == "RF" ? 1 : leg == "LH" ? 2 : 3;
        if ((seen & (1u << f)) != 0) item.fail("expected each of LF, RF, LH, RH once");
        seen |= 1u << f;
        g.order[i++] = f;
      });
    }
  });
}

}  // namespace

PluginConfig load_config(const std::string& path) {
  PluginConfig c;
  if (path.empty()) return c;
  const Value root = config::parse_yaml_file(path);
  if (root.node().IsNull()) return c;
  HqpSettings& s = c.controller;
  root.read_map([&](MapReader& m) {
    if (const auto v = m.optional("torso")) {
      v->read_map([&](MapReader& t) {
        read_vector<6>(t, "stiffness", s.torso_stiffness, 0.0, 1e4);
        read_vector<6>(t, "damping", s.torso_damping, 0.0, 1e3);
        read_number(t, "height", c.gait.torso_height, 0.2, 0.7);
      });
    }
    if (const auto v = m.optional("swing")) {
      v->read_map([&](MapReader& t) {
        read_vector<3>(t, "stiffness", s.swing_stiffness, 0.0, 1e4);
        read_vector<3>(t, "damping", s.swing_damping, 0.0, 1e3);
      });
    }
    if (const auto v = m.optional("contact")) {
      v->read_map([&](MapReader& t) {
        read_number(t, "mu", s.mu, 0.01, 2.0);
        if (const auto nv = t.optional("normal")) {
          Vec3 n = s.normal;
          read_vector<3>(t, "normal", n, -1.0, 1.0);
          if (n.norm() < 0.5 || n.z() <= 0.0) nv->fail("must be a unit-length vector with positive z");
          s.normal = n.normalized();
        }
        read_number(t, "min_normal_force", s.min_normal_force, 0.0, 200.0);
        read_bool(t, "inscribed_pyramid", s.inscribed_pyramid);
        read_number(t, "foot_radius", s.foot_radius, 0.0, 0.1);
        read_number(t, "foot_sphere_offset", s.foot_sphere_offset, -0.1, 0.1);
      });
    }
    if (const auto v = m.optional("hqp")) {
      v->read_map([&](MapReader& t) {
        read_number(t, "regularization", s.regularization, 1e-14, 1e-2);
        read_number(t, "tangential_weight", s.tangential_weight, 0.0, 1e4);
        double limit = s.torque_limit[0];
        read_number(t, "torque_limit", limit, 0.1, 200.0);
        s.torque_limit.setConstant(limit);
      });
    }
    if (const auto v = m.optional("estimate")) {
      v->read_map([&](MapReader& t) { read_number(t, "time_constant", s.estimate_time_constant, 0.0, 10.0); });
    }
    if (const auto v = m.optional("gait")) read_gait(*v, c.gait);
  });
  return c;
}

}  // namespace legd::hqp
