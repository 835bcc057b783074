#pragma once
// Model error: the simulated robot's inertial parameters perturbed, seeded, while a
// controller keeps the nominal URDF (issue 11, "model_error"). docs/simulation.md,
// "Model error".
//
// Every body with mass (the base and the twelve leg links; not the massless foot, IMU
// and payload bodies) gets, from its own random stream (legd::sim::Rng(seed)), in body
// order: its mass times (1 + u_m), its centre of mass moved by (u_x, u_y, u_z) in the
// body's frame, its principal moments of inertia times (1 + u_I), with u_m
// uniform in [-mass, mass], u_x,y,z in [-com, com], u_I in [-inertia, inertia]. One factor
// for the three moments keeps every tensor physical (the triangle inequalities hold).
//
// Not real-time safe (construction time).

#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

namespace legd::sim {

struct ModelError {
  double mass = 0.0;     ///< relative half-range of the mass factor, [0, 0.9]
  double com = 0.0;      ///< [m] half-range of each COM offset component, [0, 0.2]
  double inertia = 0.0;  ///< relative half-range of the inertia factor, [0, 0.9]
  std::uint64_t seed = 1;
  bool any() const { return mass != 0.0 || com != 0.0 || inertia != 0.0; }
};

/// What apply_model_error did to one body.
struct BodyError {
  int body = -1;              ///< MuJoCo body id
  double mass_nominal = 0.0;  ///< [kg]
  double mass = 0.0;          ///< [kg] perturbed
  double com_offset[3]{};     ///< [m] added to the COM position, body frame
  double inertia_factor = 1.0;
};

/// Perturbs `m` in place and recomputes MuJoCo's derived constants (mj_setConst with
/// `d`). Throws std::invalid_argument for ranges outside the documented bounds.
std::vector<BodyError> apply_model_error(mjModel* m, mjData* d, const ModelError& error);

}  // namespace legd::sim
