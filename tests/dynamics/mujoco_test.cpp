// legd::dynamics against MuJoCo 2.2.2 loading the same URDF, at hundreds of random states,
// after the velocity-convention map of mujoco_reference.hpp. Bound: 1e-9 relative.
#include <gtest/gtest.h>

#include <iostream>

#include "legd/dynamics/com.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "mujoco_reference.hpp"
#include "test_models.hpp"

namespace legd::dynamics {
namespace {

using test::rel_err;

struct Case {
  std::string name, path;
  bool floating;
};

std::vector<Case> cases() {
  std::vector<Case> c = {{"arm_fixed_base", test::fixture("arm.urdf"), false},
                         {"quadruped_fixture", test::fixture("quadruped.urdf"), true}};
  if (test::anymal_available()) c.push_back({"anymal_b", test::anymal_path(), true});
  return c;
}

class AgainstMujoco : public ::testing::TestWithParam<std::size_t> {};

constexpr double kTol = 1e-9;
constexpr int kStates = 300;

TEST_P(AgainstMujoco, AgreesAtRandomStates) {
  const Case c = cases()[GetParam()];
  const Model model = model_from_urdf_file(c.path, UrdfOptions{c.floating});
  test::MujocoReference mj(model, c.path);
  Data d(model);

  // Same mass, same bodies for every frame we will compare.
  // (bodies welded to the world, body_weldid 0, are not part of our fixed-base model)
  double mj_mass = 0;
  for (int b = 0; b < mj.m()->nbody; ++b) {
    if (mj.m()->body_weldid[b] != 0) mj_mass += mj.m()->body_mass[b];
  }
  EXPECT_NEAR(mj_mass, model.total_mass + 0.0, 1e-12 * mj_mass) << "MuJoCo and we disagree on the mass";
  std::vector<std::pair<int, int>> frames;  // (our frame, mj body)
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    const int b = mj.body_id(model.frames[static_cast<std::size_t>(f)].name);
    if (b > 0) frames.emplace_back(f, b);
  }
  ASSERT_GE(frames.size(), model.frames.size() - 1) << "every URDF link should be a MuJoCo body";

  std::mt19937 rng(42);
  Eigen::VectorXd q, v;
  Matrix6Xd J(6, model.nv), J_local(6, model.nv);
  double e_M = 0, e_h = 0, e_g = 0, e_aba = 0, e_p = 0, e_R = 0, e_J = 0, e_drift = 0,
         e_com = 0, e_energy = 0, e_vlocal = 0;
  for (int s = 0; s < kStates; ++s) {
    test::random_state(model, rng, q, v);
    mj.set_state(q, v);
    e_M = std::max(e_M, rel_err(mass_matrix(model, d, q), mj.mass_matrix()));
    e_h = std::max(e_h, rel_err(nonlinear_effects(model, d, q, v), mj.nonlinear_effects()));
    e_energy = std::max(e_energy, std::abs(kinetic_energy(model, d, q, v) - mj.d()->energy[1]) /
                                      std::max(1.0, std::abs(mj.d()->energy[1])));
    if (model.floating_base) {  // a fixed base's welded links count in MuJoCo's, not ours
      const int root = mj.body_id(model.body_names[0]);
      e_com = std::max(e_com, rel_err(center_of_mass(model, d, q),
                                      Eigen::Map<const Eigen::Vector3d>(mj.d()->subtree_com + 3 * root).eval(), 1.0));
      e_energy = std::max(e_energy, std::abs(potential_energy(model, d, q) - mj.d()->energy[0]) /
                                        std::max(1.0, std::abs(mj.d()->energy[0])));
    }
    forward_kinematics(model, d, q, v);
    for (const auto& [f, b] : frames) {
      const auto uf = static_cast<std::size_t>(f);
      const Eigen::Map<const Eigen::Vector3d> xpos(mj.d()->xpos + 3 * b);
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(mj.d()->xmat + 9 * b);
      e_p = std::max(e_p, rel_err(d.p_WF[uf], xpos.eval(), 1.0));
      e_R = std::max(e_R, (d.R_WF[uf] - xmat).norm());
      frame_jacobian(model, d, f, ReferenceFrame::kWorldAligned, J);
      e_J = std::max(e_J, rel_err(Eigen::MatrixXd(J), mj.body_jacobian(b), 1.0));
      // local twist: frame_velocity(kLocal), and the local Jacobian times v
      const Vector6d mj_local = mj.body_velocity_local(b);
      frame_jacobian(model, d, f, ReferenceFrame::kLocal, J_local);
      e_vlocal = std::max({e_vlocal, rel_err(frame_velocity(model, d, f, ReferenceFrame::kLocal), mj_local, 1.0),
                           rel_err((J_local * v).eval(), mj_local, 1.0)});
      e_drift = std::max(e_drift, rel_err(frame_drift(model, d, f, ReferenceFrame::kWorldAligned),
                                          mj.body_drift(b), 1.0));
    }
    // Gravity alone (v = 0) and forward dynamics.
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
    mj.set_state(q, zero);
    e_g = std::max(e_g, rel_err(gravity_vector(model, d, q), mj.nonlinear_effects()));
    mj.set_state(q, v);
    const Eigen::VectorXd tau = test::random_vector(model.nv, rng, 10.0);
    e_aba = std::max(e_aba, rel_err(aba(model, d, q, v, tau), mj.forward_dynamics(tau)));
  }
  std::cout << c.name << " worst relative errors over " << kStates << " states: M " << e_M
            << ", h " << e_h << ", g " << e_g << ", aba " << e_aba << ", frame positions " << e_p
            << ", orientations " << e_R << ", Jacobians " << e_J << ", local twists " << e_vlocal
            << ", Jdot v " << e_drift
            << ", com " << e_com << ", energies " << e_energy << "\n";
  EXPECT_LT(e_M, kTol);
  EXPECT_LT(e_h, kTol);
  EXPECT_LT(e_g, kTol);
  EXPECT_LT(e_aba, 1e-8);  // through MuJoCo's own factorisation of a worse-conditioned M
  EXPECT_LT(e_p, kTol);
  EXPECT_LT(e_R, kTol);
  EXPECT_LT(e_J, kTol);
  EXPECT_LT(e_vlocal, kTol);
  EXPECT_LT(e_drift, kTol);
  EXPECT_LT(e_com, kTol);
  EXPECT_LT(e_energy, kTol);
}

INSTANTIATE_TEST_SUITE_P(Robots, AgainstMujoco, ::testing::Range<std::size_t>(0, cases().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& p) { return cases()[p.param].name; });

}  // namespace
}  // namespace legd::dynamics
