// Fuzz target: the URDF loader (legd::dynamics::model_from_urdf_string: urdfdom parses,
// legd checks and builds the tree). Properties, beyond "no crash, no UB":
//   - bad input is a UrdfError with a message (no other exception escapes);
//   - a model it accepts is one the dynamics can use: parents before children, positive
//     masses, physical inertias (symmetric, moments >= 0), unit joint axes, and
//     nv = 6 + joints (floating base).
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "fuzz_support.hpp"
#include "legd/dynamics/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  legd::dynamics::Model model;
  try {
    model = legd::dynamics::model_from_urdf_string(xml, {}, "<fuzz>");
  } catch (const legd::dynamics::UrdfError& e) {
    LEGD_FUZZ_CHECK(e.what()[0] != '\0');
    return 0;
  }
  LEGD_FUZZ_CHECK(model.floating_base && model.nbodies >= 1 && model.nv >= 6);
  LEGD_FUZZ_CHECK(model.nq == model.nv + 1 && model.nv == 6 + (model.nbodies - 1));
  for (int i = 0; i < model.nbodies; ++i) {
    const auto b = static_cast<std::size_t>(i);
    LEGD_FUZZ_CHECK(model.parent[b] < i);
    LEGD_FUZZ_CHECK(std::isfinite(model.mass[b]) && model.mass[b] > 0.0);
    LEGD_FUZZ_CHECK(model.com[b].allFinite() && model.I_com[b].allFinite());
    // A physical rotational inertia: symmetric, principal moments >= 0.
    const Eigen::Matrix3d& I = model.I_com[b];
    LEGD_FUZZ_CHECK((I - I.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + I.cwiseAbs().maxCoeff()));
    LEGD_FUZZ_CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff() >=
                    -1e-9 * (1.0 + I.cwiseAbs().maxCoeff()));
    LEGD_FUZZ_CHECK(model.R_PJ[b].allFinite() && model.p_PJ[b].allFinite());
    if (model.joint_type[b] == legd::dynamics::JointType::kRevolute) {
      LEGD_FUZZ_CHECK(std::abs(model.axis[b].norm() - 1.0) < 1e-9);
    }
  }
  LEGD_FUZZ_CHECK(std::isfinite(model.total_mass) && model.total_mass > 0.0);
  return 0;
}
