// Algorithm-against-algorithm identities on every test model (fixed-base arm, floating
// quadruped fixture, programmatic tree, and config/robot/anymal_b.urdf when present).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "legd/dynamics/com.hpp"
#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "legd/dynamics/whole_body.hpp"
#include "test_models.hpp"

namespace legd::dynamics {
namespace {

using test::rel_err;

const std::vector<test::NamedModel>& models() {
  static const std::vector<test::NamedModel> m = test::all_models();
  return m;
}

class Identities : public ::testing::TestWithParam<std::size_t> {
 protected:
  const Model& model() const { return models()[GetParam()].model; }
};

constexpr int kStates = 200;

TEST_P(Identities, MassMatrixIsSymmetricPositiveDefinite) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(1);
  Eigen::VectorXd q, v;
  double min_eig = 1e300;
  for (int s = 0; s < kStates; ++s) {
    test::random_state(m, rng, q, v);
    mass_matrix(m, d, q);
    EXPECT_EQ((d.M - d.M.transpose()).cwiseAbs().maxCoeff(), 0.0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.M);
    min_eig = std::min(min_eig, eig.eigenvalues().minCoeff());
  }
  EXPECT_GT(min_eig, 0.0);
}

TEST_P(Identities, RneaIsMassMatrixTimesAccelerationPlusNonlinearEffects) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(2);
  Eigen::VectorXd q, v;
  double worst0 = 0, worst = 0, worst_g = 0;
  for (int s = 0; s < kStates; ++s) {
    test::random_state(m, rng, q, v);
    const Eigen::VectorXd a = test::random_vector(m.nv, rng, 5.0);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    const Eigen::VectorXd tau0 = rnea(m, d, q, v, zero);
    const Eigen::VectorXd h = nonlinear_effects(m, d, q, v);
    worst0 = std::max(worst0, rel_err(tau0, h));  // RNEA(q, v, 0) = h
    const Eigen::VectorXd tau = rnea(m, d, q, v, a);
    const Eigen::MatrixXd M = mass_matrix(m, d, q);
    worst = std::max(worst, rel_err(tau, (M * a + h).eval()));
    const Eigen::VectorXd g = gravity_vector(m, d, q);
    worst_g = std::max(worst_g, rel_err(g, rnea(m, d, q, zero, zero)));
  }
  EXPECT_LT(worst0, 1e-14);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_g, 1e-12);
}

TEST_P(Identities, CrbaColumnIsRneaOfUnitAccelerationMinusGravity) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(3);
  Eigen::VectorXd q, v;
  double worst = 0;
  for (int s = 0; s < 50; ++s) {
    test::random_state(m, rng, q, v);
    const Eigen::MatrixXd M = mass_matrix(m, d, q);
    const Eigen::VectorXd g = gravity_vector(m, d, q);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    Eigen::MatrixXd M_rnea(m.nv, m.nv);
    for (int i = 0; i < m.nv; ++i) {
      M_rnea.col(i) = rnea(m, d, q, zero, Eigen::VectorXd::Unit(m.nv, i)) - g;
    }
    worst = std::max(worst, rel_err(M, M_rnea));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST_P(Identities, AbaInvertsRnea) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(4);
  Eigen::VectorXd q, v;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    test::random_state(m, rng, q, v);
    const Eigen::VectorXd a = test::random_vector(m.nv, rng, 5.0);
    const Eigen::VectorXd tau = rnea(m, d, q, v, a);
    worst = std::max(worst, rel_err(aba(m, d, q, v, tau), a));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST_P(Identities, SparseFactorisationSolvesMassMatrix) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(5);
  Eigen::VectorXd q, v;
  double worst = 0, worst_rec = 0;
  for (int s = 0; s < kStates; ++s) {
    test::random_state(m, rng, q, v);
    mass_matrix(m, d, q);
    factorize_mass_matrix(m, d);
    const Eigen::VectorXd b = test::random_vector(m.nv, rng);
    Eigen::VectorXd x = b;
    solve_mass_matrix(m, d, x);
    worst = std::max(worst, rel_err((d.M * x).eval(), b));
    // M = L' D L with L unit lower, L(k, i) = LD(i, k) on the tree pattern only.
    Eigen::MatrixXd L = Eigen::MatrixXd::Identity(m.nv, m.nv);
    for (int k = 0; k < m.nv; ++k) {
      for (int i = m.dof_parent[static_cast<std::size_t>(k)]; i >= 0;
           i = m.dof_parent[static_cast<std::size_t>(i)]) {
        L(k, i) = d.LD(i, k);
      }
    }
    const Eigen::MatrixXd D = d.LD.diagonal().asDiagonal();
    worst_rec = std::max(worst_rec, rel_err((L.transpose() * D * L).eval(), d.M));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_rec, 1e-12);
}

// Frame pose along q(t) = integrate(q, v, t).
struct Pose {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

Pose frame_pose_at(const Model& m, Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                   double t, int frame) {
  Eigen::VectorXd qt(m.nq);
  integrate(m, q, v, t, qt);
  forward_kinematics(m, d, qt);
  return {d.R_WF[static_cast<std::size_t>(frame)], d.p_WF[static_cast<std::size_t>(frame)]};
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST_P(Identities, FrameJacobiansMatchFiniteDifferences) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(6);
  Eigen::VectorXd q, v;
  Matrix6Xd Jw(6, m.nv), Jl(6, m.nv);
  Matrix3Xd Jp(3, m.nv);
  const double h = 1e-5;
  double worst = 0;
  int checked = 0;
  for (int s = 0; s < 20; ++s) {
    test::random_state(m, rng, q, v);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      const Pose plus = frame_pose_at(m, d, q, v, h, f);
      const Pose minus = frame_pose_at(m, d, q, v, -h, f);
      forward_kinematics(m, d, q, v);
      const Eigen::Matrix3d R = d.R_WF[static_cast<std::size_t>(f)];
      Vector6d fd_w;
      fd_w << (plus.p - minus.p) / (2 * h), log_so3(plus.R * minus.R.transpose()) / (2 * h);
      Vector6d fd_l;
      fd_l << R.transpose() * fd_w.head<3>(), R.transpose() * fd_w.tail<3>();
      frame_jacobian(m, d, f, ReferenceFrame::kWorldAligned, Jw);
      frame_jacobian(m, d, f, ReferenceFrame::kLocal, Jl);
      const Vector6d vw = Jw * v, vl = Jl * v;
      worst = std::max({worst, rel_err(vw, fd_w, 1e-3), rel_err(vl, fd_l, 1e-3)});
      // frame_velocity agrees with J v
      worst = std::max({worst, rel_err(frame_velocity(m, d, f, ReferenceFrame::kWorldAligned), vw, 1e-3),
                        rel_err(frame_velocity(m, d, f, ReferenceFrame::kLocal), vl, 1e-3)});
      const Frame& fr = m.frames[static_cast<std::size_t>(f)];
      if (fr.body >= 0) {
        point_jacobian(m, d, fr.body, fr.p_BF, Jp);
        worst = std::max(worst, rel_err((Jp * v).eval(), fd_w.head<3>().eval(), 1e-3));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
  EXPECT_LT(worst, 1e-6);
}

TEST_P(Identities, DriftTermsMatchFiniteDifferencesOfJacobians) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(7);
  Eigen::VectorXd q, v, qt(m.nq);
  Matrix6Xd Jp(6, m.nv), Jm(6, m.nv);
  Matrix3Xd Pp(3, m.nv), Pm(3, m.nv);
  const double h = 1e-5;
  double worst = 0;
  for (int s = 0; s < 20; ++s) {
    test::random_state(m, rng, q, v);
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      const Frame& fr = m.frames[static_cast<std::size_t>(f)];
      for (auto rf : {ReferenceFrame::kWorldAligned, ReferenceFrame::kLocal}) {
        integrate(m, q, v, h, qt);
        forward_kinematics(m, d, qt);
        frame_jacobian(m, d, f, rf, Jp);
        if (fr.body >= 0) point_jacobian(m, d, fr.body, fr.p_BF, Pp);
        integrate(m, q, v, -h, qt);
        forward_kinematics(m, d, qt);
        frame_jacobian(m, d, f, rf, Jm);
        if (fr.body >= 0) point_jacobian(m, d, fr.body, fr.p_BF, Pm);
        const Vector6d fd = (Jp - Jm) * v / (2 * h);
        forward_kinematics(m, d, q, v);
        worst = std::max(worst, rel_err(frame_drift(m, d, f, rf), fd, 1e-2));
        if (fr.body >= 0) {
          const Eigen::Vector3d fdp = (Pp - Pm) * v / (2 * h);
          worst = std::max(worst, rel_err(point_drift(m, d, fr.body, fr.p_BF), fdp, 1e-2));
        }
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
}

TEST_P(Identities, KineticEnergyRateIsPowerOfNonGravityForces) {
  // Free motion under tau: d/dt (1/2 v' M v) = v' (tau - g). Central difference along the
  // ABA trajectory q(t) = q (+) (v t + a t^2 / 2), v(t) = v + a t (errors are O(t^3) in q
  // and O(t^2) in v, both cancelling to O(h^2) in the central difference).
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(8);
  Eigen::VectorXd q, v, qt(m.nq);
  const double h = 1e-4;
  double worst = 0, worst_ke = 0, worst_pe = 0;
  for (int s = 0; s < 50; ++s) {
    test::random_state(m, rng, q, v);
    // tau producing moderate accelerations (|a| <= 5), so the O(h^2) error stays small
    const Eigen::VectorXd tau = rnea(m, d, q, v, test::random_vector(m.nv, rng, 5.0));
    const Eigen::VectorXd a = aba(m, d, q, v, tau);
    const Eigen::VectorXd g = gravity_vector(m, d, q);
    const double power = v.dot(tau - g);
    const auto ke_at = [&](double t) {
      integrate(m, q, (v * t + 0.5 * a * t * t).eval(), 1.0, qt);
      return kinetic_energy(m, d, qt, (v + a * t).eval());
    };
    const double rate = (ke_at(h) - ke_at(-h)) / (2 * h);
    worst = std::max(worst, std::abs(rate - power) / std::max(1.0, std::abs(power)));
    const Eigen::MatrixXd M = mass_matrix(m, d, q);
    const double ke = kinetic_energy(m, d, q, v);
    worst_ke = std::max(worst_ke, std::abs(ke - 0.5 * v.dot(M * v)) / ke);
    // d/dt PE along q (+) v t equals g' v.
    integrate(m, q, v, h, qt);
    const double pe_p = potential_energy(m, d, qt);
    integrate(m, q, v, -h, qt);
    const double pe_m = potential_energy(m, d, qt);
    worst_pe = std::max(worst_pe, std::abs((pe_p - pe_m) / (2 * h) - g.dot(v)) / std::max(1.0, std::abs(g.dot(v))));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_ke, 1e-12);
  EXPECT_LT(worst_pe, 1e-6);
}

TEST_P(Identities, ComJacobianMatchesFiniteDifferences) {
  const Model& m = model();
  Data d(m);
  std::mt19937 rng(9);
  Eigen::VectorXd q, v, qt(m.nq);
  const double h = 1e-5;
  double worst = 0, worst_pos = 0;
  for (int s = 0; s < 50; ++s) {
    test::random_state(m, rng, q, v);
    integrate(m, q, v, h, qt);
    const Eigen::Vector3d cp = center_of_mass(m, d, qt);
    integrate(m, q, v, -h, qt);
    const Eigen::Vector3d cm = center_of_mass(m, d, qt);
    const Eigen::Vector3d c0 = center_of_mass(m, d, q);
    const Matrix3Xd J = com_jacobian(m, d, q);
    worst = std::max(worst, rel_err((J * v).eval(), ((cp - cm) / (2 * h)).eval(), 1e-3));
    worst_pos = std::max(worst_pos, (d.p_WC - c0).norm());
    // COM from the composite inertia of the whole robot (CRBA's root composite).
    if (m.floating_base) {
      crba(m, d);
      worst_pos = std::max(worst_pos, (d.I_C[0].h / d.I_C[0].m - c0).norm());
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_pos, 1e-12);
}

TEST_P(Identities, WholeBodyBundleEqualsIndividualCalls) {
  const Model& m = model();
  if (m.frames.size() < 2) GTEST_SKIP();
  Data d(m), d2(m);
  std::vector<int> contacts;
  for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
    if (m.frames[static_cast<std::size_t>(f)].body >= 0) contacts.push_back(f);
  }
  WholeBodyTerms terms(m, contacts, contacts.front());
  std::mt19937 rng(10);
  Eigen::VectorXd q, v;
  Matrix3Xd Jp(3, m.nv);
  Matrix6Xd J6(6, m.nv);
  for (int s = 0; s < 20; ++s) {
    test::random_state(m, rng, q, v);
    compute_whole_body_terms(m, d, q, v, terms);
    EXPECT_LT(rel_err(d.M, mass_matrix(m, d2, q)), 1e-15);
    EXPECT_LT(rel_err(d.h, nonlinear_effects(m, d2, q, v)), 1e-15);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const Frame& fr = m.frames[static_cast<std::size_t>(contacts[c])];
      point_jacobian(m, d2, fr.body, fr.p_BF, Jp);
      EXPECT_LT(rel_err(terms.J_contact[c], Jp), 1e-15);
      EXPECT_LT(rel_err(terms.drift_contact[c],
                        frame_drift(m, d2, contacts[c], ReferenceFrame::kWorldAligned).head<3>().eval()),
                1e-15);
    }
    frame_jacobian(m, d2, terms.base_frame, ReferenceFrame::kWorldAligned, J6);
    EXPECT_LT(rel_err(terms.J_base, J6), 1e-15);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Identities,
                         ::testing::Range<std::size_t>(0, models().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& p) {
                           return models()[p.param].name;
                         });

}  // namespace
}  // namespace legd::dynamics
