#pragma once
// The MuJoCo model of the robot, made from our URDF (config/robot/anymal_b.urdf).
//
// build_model() loads the URDF with MuJoCo's importer (fixed base), saves it as MJCF,
// edits that text (a free joint on the root body, a collision box on it, an IMU site
// with accelerometer, gyro and orientation sensors, a massless welded payload body, a
// ground plane) and reloads it; then it sets every contact parameter on the compiled
// model (only the foot spheres, the base box, the leg capsules and the ground collide,
// the robot's geoms with the ground only). docs/simulation.md
// explains each choice.
//
// Not real-time safe (allocates, reads and writes temporary files, throws
// std::runtime_error / std::invalid_argument). Not thread-safe: MuJoCo's "last loaded
// XML" is global.

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace legd::sim {

inline constexpr std::size_t kNumJoints = 12;
inline constexpr std::size_t kNumFeet = 4;

/// The ground: an infinite plane through the world origin, tilted by `slope` about
/// `slope_axis` (world frame) so that its normal is R(axis, slope) * z_W.
struct GroundParams {
  double slope = 0.0;                               ///< [rad]
  Eigen::Vector3d slope_axis = Eigen::Vector3d::UnitY();  ///< unit vector, world frame
  double friction = 1.0;                            ///< Coulomb coefficient mu
  /// MuJoCo's impratio: frictional-to-normal constraint impedance of the elliptic cones.
  /// 1 (MuJoCo's default): a stance foot under a steady tangential load creeps at a speed
  /// proportional to it (about 23 mm/s on a 10 degree slope); larger values make friction
  /// harder (10: a tenth of that). docs/simulation.md
  double impratio = 1.0;
};

/// Contact model. MuJoCo's soft contacts: solref = (time constant [s], damping ratio),
/// solimp = (d0, dwidth, width [m]); condim 3 (normal + 2-D sliding friction) with an
/// elliptic friction cone.
struct ContactParams {
  std::array<double, 2> solref{0.005, 1.0};
  std::array<double, 3> solimp{0.9, 0.95, 0.001};
  double margin = 0.0;             ///< [m] contact detection margin
  bool base_collision = true;      ///< the base box collides with the ground (falls)
  /// [m] half-sizes of the base collision box, centred at base_box_center (base frame).
  Eigen::Vector3d base_box_half_size{0.27, 0.10, 0.07};
  Eigen::Vector3d base_box_center{0.0, 0.0, 0.0};
  /// Capsules on the thighs (hip flexion joint to knee) and shanks (knee to
  /// `shank_fraction` of the way to the foot sphere's centre) collide with the ground,
  /// so that a fallen robot lies on its legs instead of sinking them into the floor.
  /// They stay clear of the ground in any stance where only the feet should touch.
  bool leg_collision = true;
  double thigh_radius = 0.04;    ///< [m]
  double shank_radius = 0.025;   ///< [m]
  double shank_fraction = 0.7;   ///< (0, 1)
};

struct ModelParams {
  std::filesystem::path urdf;           ///< the robot's URDF
  /// The actuated joints in legd's order (LF, RF, LH, RH; HAA, HFE, KFE).
  std::vector<std::string> joint_order{"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE",
                                       "RF_KFE", "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA",
                                       "RH_HFE", "RH_KFE"};
  std::vector<std::string> foot_bodies{"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};
  std::string base_body = "base";   ///< the root link; gets the free joint
  std::string imu_body = "imu_link";
  double timestep = 0.0005;         ///< [s] physics step
  GroundParams ground;
  ContactParams contact;
  double gravity = 9.81;            ///< [m/s^2] along -z_W
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

/// Where things are in the compiled model, all found by name.
struct ModelIndex {
  int base_body = -1;
  int imu_site = -1;
  int payload_body = -1;
  int floor_geom = -1;
  int base_geom = -1;  ///< -1 without base collision
  std::array<int, kNumJoints> joint_id{};
  std::array<int, kNumJoints> qpos_adr{};  ///< index into qpos of each joint (legd order)
  std::array<int, kNumJoints> dof_adr{};   ///< index into qvel / qfrc_applied
  std::array<int, kNumFeet> foot_body{};
  std::array<int, kNumFeet> foot_geom{};   ///< the foot's contact sphere
  std::array<int, kNumFeet> thigh_geom{};  ///< per leg; -1 without leg collision
  std::array<int, kNumFeet> shank_geom{};  ///< per leg; -1 without leg collision
  double foot_radius = 0.0;                ///< [m] (the first foot's; all are checked equal)
  int acc_adr = -1;   ///< sensordata index of the accelerometer (3 values)
  int gyro_adr = -1;  ///< of the gyro (3)
  int quat_adr = -1;  ///< of the IMU orientation, site -> world, (w, x, y, z) (4)
  /// [m] the IMU site in the base frame, and its orientation (w, x, y, z) relative to it.
  Eigen::Vector3d p_BI = Eigen::Vector3d::Zero();
  Eigen::Vector4d quat_BI{1.0, 0.0, 0.0, 0.0};
};

struct BuiltModel {
  ModelPtr model;
  ModelIndex index;
  std::string mjcf;  ///< the MJCF text that was compiled (for inspection and docs)
};

/// Builds the floating-base model. Throws with the reason if the URDF does not load,
/// a named body or joint is missing, a joint is not a hinge, or a foot has no sphere.
BuiltModel build_model(const ModelParams& params);

}  // namespace legd::sim
