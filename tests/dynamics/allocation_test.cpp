// Zero heap allocations in every algorithm once Data (and WholeBodyTerms) exist.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "legd/dynamics/com.hpp"
#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/dynamics.hpp"
#include "legd/dynamics/jacobians.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "legd/dynamics/whole_body.hpp"
#include "legd/testing/alloc_counter.hpp"
#include "test_models.hpp"

namespace legd::dynamics {
namespace {

using legd::testing::AllocationCounter;

class ZeroAllocation : public ::testing::TestWithParam<int> {};

TEST_P(ZeroAllocation, EveryAlgorithm) {
  const Model m = GetParam() == 0 ? model_from_urdf_file(test::fixture("quadruped.urdf"))
                                  : model_from_urdf_file(test::fixture("arm.urdf"), UrdfOptions{false});
  Data d(m);
  std::mt19937 rng(11);
  Eigen::VectorXd q, v, q2(m.nq), dv(m.nv);
  test::random_state(m, rng, q, v);
  const Eigen::VectorXd a = test::random_vector(m.nv, rng);
  const Eigen::VectorXd tau = test::random_vector(m.nv, rng);
  Eigen::VectorXd x = test::random_vector(m.nv, rng);
  Matrix6Xd J6(6, m.nv);
  Matrix3Xd J3(3, m.nv);
  std::vector<int> contacts;
  for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
    if (m.frames[static_cast<std::size_t>(f)].body >= 0) contacts.push_back(f);
  }
  WholeBodyTerms terms(m, contacts, contacts.front());
  const int frame = contacts.back();
  const int body = m.frames[static_cast<std::size_t>(frame)].body;
  double sink = 0;

  struct Step {
    const char* name;
    std::function<void()> run;
  };
  const std::vector<Step> steps = {
      {"forward_kinematics(q)", [&] { forward_kinematics(m, d, q); }},
      {"forward_kinematics(q,v)", [&] { forward_kinematics(m, d, q, v); }},
      {"compute_world_inertias", [&] { compute_world_inertias(m, d); }},
      {"frame_velocity", [&] { sink += frame_velocity(m, d, frame, ReferenceFrame::kLocal)[0]; }},
      {"frame_jacobian world", [&] { frame_jacobian(m, d, frame, ReferenceFrame::kWorldAligned, J6); }},
      {"frame_jacobian local", [&] { frame_jacobian(m, d, frame, ReferenceFrame::kLocal, J6); }},
      {"body_jacobian", [&] { body_jacobian(m, d, body, ReferenceFrame::kLocal, J6); }},
      {"point_jacobian", [&] { point_jacobian(m, d, body, Eigen::Vector3d(0.1, 0.2, 0.3), J3); }},
      {"frame_drift", [&] { sink += frame_drift(m, d, frame, ReferenceFrame::kLocal)[0]; }},
      {"point_drift", [&] { sink += point_drift(m, d, body, Eigen::Vector3d(0.1, 0.2, 0.3))[0]; }},
      {"rnea", [&] { sink += rnea(m, d, q, v, a)[0]; }},
      {"nonlinear_effects", [&] { sink += nonlinear_effects(m, d, q, v)[0]; }},
      {"gravity_vector", [&] { sink += gravity_vector(m, d, q)[0]; }},
      {"crba", [&] { sink += crba(m, d)(0, 0); }},
      {"mass_matrix", [&] { sink += mass_matrix(m, d, q)(0, 0); }},
      {"factorize_mass_matrix", [&] { factorize_mass_matrix(m, d); }},
      {"solve_mass_matrix", [&] { solve_mass_matrix(m, d, x); }},
      {"aba", [&] { sink += aba(m, d, q, v, tau)[0]; }},
      {"center_of_mass", [&] { sink += center_of_mass(m, d, q)[0]; }},
      {"com_jacobian", [&] { sink += com_jacobian(m, d, q)(0, 0); }},
      {"kinetic_energy", [&] { sink += kinetic_energy(m, d, q, v); }},
      {"potential_energy", [&] { sink += potential_energy(m, d, q); }},
      {"integrate", [&] { integrate(m, q, v, 0.01, q2); }},
      {"difference", [&] { difference(m, q, q2, dv); }},
      {"normalize", [&] { normalize(m, q2); }},
      {"compute_whole_body_terms", [&] { compute_whole_body_terms(m, d, q, v, terms); }},
  };
  for (const Step& s : steps) {
    s.run();  // warm-up outside the counter (nothing should be lazily allocated either)
    AllocationCounter counter;
    for (int i = 0; i < 3; ++i) s.run();
    EXPECT_EQ(counter.allocations(), 0u) << s.name;
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(ZeroAllocationCounter, WouldSeeAnAllocatingAlgorithm) {
  // The same pattern catches an allocation: a dynamic-size temporary inside the scope.
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  Data d(m);
  const Eigen::VectorXd q = neutral(m);
  AllocationCounter counter;
  const Eigen::MatrixXd copy = mass_matrix(m, d, q);  // copying the result allocates
  EXPECT_GT(counter.allocations(), 0u);
  EXPECT_GT(copy(0, 0), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Models, ZeroAllocation, ::testing::Values(0, 1));

}  // namespace
}  // namespace legd::dynamics
