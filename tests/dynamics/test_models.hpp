#pragma once
// Models and random states shared by the dynamics tests.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "legd/dynamics/builder.hpp"
#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/model.hpp"
#include "legd/dynamics/urdf.hpp"
#include "legd/testing/paths.hpp"

namespace legd::dynamics::test {

inline std::string fixture(const std::string& name) {
  return legd::testing::source_path("tests/dynamics/urdf/" + name).string();
}

inline std::string anymal_path() {
  return legd::testing::source_path("config/robot/anymal_b.urdf").string();
}

inline bool anymal_available() { return std::filesystem::exists(anymal_path()); }

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

inline LinkInertia random_inertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LinkInertia in;
  in.mass = 0.5 + 1.5 * (u(rng) + 1.0);
  in.com = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
  // principal moments satisfying the triangle inequality, random principal axes
  const Eigen::Vector3d d(0.01 + 0.01 * (u(rng) + 1.0), 0.01 + 0.01 * (u(rng) + 1.0),
                          0.015 + 0.01 * (u(rng) + 1.0));
  const Eigen::Matrix3d R = random_rotation(rng);
  in.I_com = R * d.asDiagonal() * R.transpose();
  return in;
}

/// A floating-base branching tree built programmatically: base, two 3-link limbs, one
/// 2-link limb hanging off the middle of the first, and fixed frames with and without mass.
inline Model programmatic_tree(unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto X = [&](double scale) {
    Transform t;
    t.R = random_rotation(rng);
    t.p = scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
    return t;
  };
  const auto axis = [&]() { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  ModelBuilder b("torso", true, random_inertia(rng));
  b.add_revolute("a1", "torso", "A1", X(0.3), axis(), random_inertia(rng));
  b.add_revolute("a2", "A1", "A2", X(0.3), axis(), random_inertia(rng));
  b.add_revolute("a3", "A2", "A3", X(0.3), axis(), random_inertia(rng));
  b.add_fixed("a_tip_joint", "A3", "A_tip", X(0.2));
  b.add_fixed("a_mass_joint", "A2", "A2_payload", X(0.1), random_inertia(rng));
  b.add_revolute("c1", "A2_payload", "C1", X(0.2), axis(), random_inertia(rng));
  b.add_revolute("c2", "C1", "C2", X(0.2), axis(), random_inertia(rng));
  b.add_revolute("b1", "torso", "B1", X(0.3), axis(), random_inertia(rng));
  b.add_revolute("b2", "B1", "B2", X(0.3), axis(), random_inertia(rng));
  b.add_revolute("b3", "B2", "B3", X(0.3), axis(), random_inertia(rng));
  b.add_fixed("b_tip_joint", "B3", "B_tip", X(0.2));
  b.add_frame("sensor", "B2", X(0.1));
  b.set_gravity(Eigen::Vector3d(0.3, -0.2, -9.7));
  return b.build();
}

struct NamedModel {
  std::string name;
  Model model;
};

/// The models every identity is checked on (anymal_b only when the file exists).
inline std::vector<NamedModel> all_models() {
  std::vector<NamedModel> out;
  out.push_back({"arm_fixed_base", model_from_urdf_file(fixture("arm.urdf"), UrdfOptions{false})});
  out.push_back({"quadruped_fixture", model_from_urdf_file(fixture("quadruped.urdf"))});
  out.push_back({"programmatic_tree", programmatic_tree()});
  if (anymal_available()) out.push_back({"anymal_b", model_from_urdf_file(anymal_path())});
  return out;
}

/// Random q (unit quaternion, base within 1 m, joints in [-pi, pi]) and v in [-vmax, vmax].
inline void random_state(const Model& model, std::mt19937& rng, Eigen::VectorXd& q,
                         Eigen::VectorXd& v, double vmax = 2.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  q.resize(model.nq);
  v.resize(model.nv);
  for (int i = 0; i < model.nq; ++i) q[i] = 3.14159 * u(rng);
  if (model.floating_base) {
    q.head<3>() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector4d quat(n(rng), n(rng), n(rng), n(rng));
    q.segment<4>(3) = quat.normalized();
  }
  for (int i = 0; i < model.nv; ++i) v[i] = vmax * u(rng);
}

inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = scale * u(rng);
  return x;
}

/// ||a - b|| / max(||b||, floor): the relative error the tests bound.
template <typename A, typename B>
double rel_err(const A& a, const B& b, double floor = 1e-6) {
  return (a - b).norm() / std::max(b.norm(), floor);
}

}  // namespace legd::dynamics::test
