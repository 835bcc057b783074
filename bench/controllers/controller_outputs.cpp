// Records the impedance_qp controller's outputs on a fixed set of states, or compares two
// such records: the check that a speed-up left the behaviour unchanged.
//
//   controller_outputs record <file> [urdf]   # write every output of every tick
//   controller_outputs compare <a> <b>        # max relative difference per output
//
// The states (deterministic: fixed seeds) are sequences of random ticks around the nominal
// stance (joints +-0.15 rad, base tilt 0.15 rad, velocities), with the stance set switching
// every few ticks (all sixteen masks, weighted to four feet and the triangles), in seven
// settings variants: default; low friction and tight torque limits (active constraints);
// the swing null-space variant; no internal-force term; inscribed pyramid on a tilted
// normal; compensation on; tight limits with the null-space variant. The QP warm-starts
// across the ticks of a sequence as in the daemon. Recorded per tick: the result of
// compute_motion_torque, QP status, iterations, active set, cost, joint torques, contact
// forces, tau_m, the torso force and Lambda_c.
//
// compare prints, per output, the largest |a - b| / max(1, |a|_inf) over the ticks (|a|_inf
// over that output's entries in that tick) and the number of ticks whose status, iteration
// count or active set differ; it exits 1 if any relative difference exceeds 1e-9 or a
// status differs.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "legd/dynamics/urdf.hpp"
#include "legd/impedance_qp/controller.hpp"

namespace {

using namespace legd::impedance_qp;
using Vec19 = Eigen::Matrix<double, 19, 1>;

constexpr std::array<double, kNj> kStance = {0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8};

struct Variant {
  const char* name;
  int ticks;
  void (*apply)(ControllerSettings&);
};

const Variant kVariants[] = {
    {"default", 3000, [](ControllerSettings&) {}},
    {"tight", 1000,
     [](ControllerSettings& s) {
       s.qp.mu = 0.3;
       s.qp.torque_limit = Vec12::Constant(12.0);
     }},
    {"null_space", 1000, [](ControllerSettings& s) { s.swing_null_space = true; }},
    {"no_tangential", 500, [](ControllerSettings& s) { s.qp.tangential_weight = 0.0; }},
    {"tilted", 500,
     [](ControllerSettings& s) {
       s.qp.inscribed_pyramid = true;
       s.qp.normal = Vec3(0.1, -0.15, 1.0);
       s.qp.min_normal_force = 25.0;
     }},
    {"compensation", 500, [](ControllerSettings& s) { s.compensation = true; }},
    {"tight_null_space", 500,
     [](ControllerSettings& s) {
       s.swing_null_space = true;
       s.qp.mu = 0.35;
       s.qp.torque_limit = Vec12::Constant(15.0);
     }},
};

StanceMask pick_mask(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> u(0, 99);
  const int r = u(rng);
  if (r < 40) return 0xF;
  if (r < 80) return std::array<StanceMask, 4>{0xE, 0xD, 0xB, 0x7}[static_cast<std::size_t>(r % 4)];
  return static_cast<StanceMask>(r % 16);  // any, including 0-2 feet
}

void put(std::ostream& o, const char* key, const double* x, long n) {
  o << key << ' ' << n;
  char buf[40];
  for (long i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, " %.17g", x[i]);
    o << buf;
  }
  o << '\n';
}

int record(const std::string& file, const std::string& urdf) {
  std::ofstream out(file);
  const legd::dynamics::Model model = legd::dynamics::model_from_urdf_file(urdf);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long tick_id = 0;
  for (const Variant& var : kVariants) {
    ControllerSettings s;
    var.apply(s);
    WholeBodyController c(model, s);
    std::mt19937_64 rng(std::hash<std::string>{}(var.name) & 0xFFFF);
    Vec19 q0 = Vec19::Zero();
    q0[2] = 0.5;
    q0[3] = 1.0;
    for (int i = 0; i < kNj; ++i) q0[7 + i] = kStance[static_cast<std::size_t>(i)];
    c.set_state(q0, Vec18::Zero());
    double z = 0.0;
    for (int f = 0; f < kFeet; ++f) z += c.p_foot(f).z() / kFeet;
    q0[2] -= z;
    c.set_state(q0, Vec18::Zero());
    const Vec3 p0 = c.p_WB();
    std::array<Vec3, kFeet> foot0{};
    for (int f = 0; f < kFeet; ++f) foot0[static_cast<std::size_t>(f)] = c.p_foot(f);
    StanceMask mask = kAllStance;
    for (int k = 0; k < var.ticks; ++k, ++tick_id) {
      if (k % 7 == 0) mask = pick_mask(rng);
      Vec19 q = q0;
      for (int i = 0; i < 3; ++i) q[i] += 0.03 * u(rng);
      const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.15 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
      q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
      for (int i = 0; i < kNj; ++i) q[7 + i] += 0.15 * u(rng);
      Vec18 v;
      for (int i = 0; i < 6; ++i) v[i] = 0.3 * u(rng);
      for (int i = 6; i < kNv; ++i) v[i] = 1.0 * u(rng);
      Targets t;
      t.stance = mask;
      const double phase = 0.01 * k;
      t.p_WB = p0 + Vec3(0.04 * std::sin(phase), 0.03 * std::cos(phase), 0.02 * std::sin(2 * phase));
      t.v_WB = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.05 * u(rng));
      t.a_WB = Vec3(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
      t.R_WB = Eigen::AngleAxisd(0.1 * u(rng), Vec3::UnitZ()).toRotationMatrix();
      t.w_WB = Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng));
      t.dw_WB = Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
      for (int f = 0; f < kFeet; ++f) {
        const std::size_t i = static_cast<std::size_t>(f);
        t.foot[i] = foot0[i] + Vec3(0.05 * u(rng), 0.05 * u(rng), 0.04 * (1.0 + u(rng)));
        t.foot_vel[i] = Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
        t.foot_acc[i] = Vec3(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
      }
      c.set_state(q, v);
      const bool ok = c.compute_motion_torque(t);
      c.update_estimate(0.0025);
      out << "tick " << tick_id << ' ' << var.name << ' ' << mask << ' ' << (ok ? 1 : 0) << '\n';
      if (!ok) continue;
      const ContactQpResult& r = c.solve_qp();
      out << "status " << static_cast<int>(r.status) << ' ' << r.iterations << ' ' << r.active_bits << ' '
          << r.active_count << ' ' << (r.fallback ? 1 : 0) << '\n';
      put(out, "cost", &r.cost, 1);
      put(out, "tau", r.tau.data(), kNj);
      put(out, "lambda", r.lambda.data(), r.lambda.size());
      put(out, "tau_m", c.tau_m().data(), kNv);
      put(out, "F_b", c.torso_force().data(), 6);
      put(out, "Lambda_b", c.torso_lambda().data(), 36);
    }
  }
  std::printf("recorded %ld ticks to %s\n", tick_id, file.c_str());
  return 0;
}

struct Tick {
  std::string header, status;
  std::map<std::string, std::vector<double>> values;
};

std::vector<Tick> load(const std::string& file) {
  std::ifstream in(file);
  std::vector<Tick> ticks;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "tick") {
      ticks.push_back({line, "", {}});
    } else if (key == "status") {
      ticks.back().status = line;
    } else {
      long n = 0;
      ls >> n;
      std::vector<double> x(static_cast<std::size_t>(n));
      for (double& v : x) ls >> v;
      ticks.back().values[key] = x;
    }
  }
  return ticks;
}

int compare(const std::string& fa, const std::string& fb) {
  const std::vector<Tick> a = load(fa), b = load(fb);
  if (a.size() != b.size()) {
    std::printf("tick counts differ: %zu vs %zu\n", a.size(), b.size());
    return 1;
  }
  std::map<std::string, double> worst;
  std::map<std::string, long> worst_tick;
  long status_diff = 0, iter_diff = 0, header_diff = 0, qp_ticks = 0;
  for (std::size_t t = 0; t < a.size(); ++t) {
    if (a[t].header != b[t].header) ++header_diff;
    if (!a[t].status.empty()) ++qp_ticks;
    std::istringstream sa(a[t].status), sb(b[t].status);
    std::string ka, kb;
    int st_a = -1, st_b = -1, it_a = 0, it_b = 0;
    sa >> ka >> st_a >> it_a;
    sb >> kb >> st_b >> it_b;
    if (st_a != st_b) ++status_diff;
    if (a[t].status != b[t].status) ++iter_diff;
    for (const auto& [key, xa] : a[t].values) {
      const auto it = b[t].values.find(key);
      if (it == b[t].values.end() || it->second.size() != xa.size()) {
        ++header_diff;
        continue;
      }
      double scale = 1.0, diff = 0.0;
      for (std::size_t i = 0; i < xa.size(); ++i) {
        scale = std::max(scale, std::abs(xa[i]));
        diff = std::max(diff, std::abs(xa[i] - it->second[i]));
      }
      const double rel = diff / scale;
      if (rel >= worst[key]) {
        worst[key] = rel;
        worst_tick[key] = static_cast<long>(t);
      }
    }
  }
  std::printf("%zu ticks (%ld with a QP solve); ticks whose state/mask/ok differ: %ld; QP status "
              "differs: %ld; status/iterations/active set line differs: %ld\n",
              a.size(), qp_ticks, header_diff, status_diff, iter_diff);
  bool ok = header_diff == 0 && status_diff == 0;
  for (const auto& [key, rel] : worst) {
    std::printf("  %-9s max relative difference %.3g (tick %ld)\n", key.c_str(), rel, worst_tick[key]);
    ok = ok && rel <= 1e-9;
  }
  std::printf(ok ? "EQUIVALENT (<= 1e-9)\n" : "DIFFERENT\n");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "record" && argc >= 3) {
    return record(argv[2], argc > 3 ? argv[3] : std::string(LEGD_SOURCE_DIR) + "/config/robot/anymal_b.urdf");
  }
  if (mode == "compare" && argc >= 4) return compare(argv[2], argv[3]);
  std::fprintf(stderr, "usage: controller_outputs record <file> [urdf] | compare <a> <b>\n");
  return 2;
}
