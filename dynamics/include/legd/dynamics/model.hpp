#pragma once
// The immutable description of a rigid-body tree. Built once by ModelBuilder or the URDF
// front end (legd/dynamics/urdf.hpp), never changed afterwards; every algorithm takes it as
// `const Model&`. Not real-time safe to build; reading it is.
//
// Topology: bodies 0..nbodies-1 sorted so that parent[i] < i (parent -1 is the world).
// Each body carries the joint that connects it to its parent; body frame == joint frame
// (the URDF child-link frame). Fixed joints do not exist here: their links are merged
// into the moving body they hang from and remain reachable as Frames.
//
// Configuration q (size nq) and velocity v (size nv), see docs/dynamics.md:
//   floating base: q = [p_WB (3), quaternion of R_WB as (w, x, y, z) (4), joint angles]
//                  v = [v_B (3), w_B (3), joint rates]   (base twist in the BASE frame B:
//                      v_B = R_WB' d/dt p_WB, w_B = angular velocity of B in B)
//   fixed base:    q = joint angles, v = joint rates.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace legd::dynamics {

enum class JointType : std::uint8_t {
  kFree,      ///< 6-DoF floating base (only body 0), nq 7, nv 6.
  kRevolute,  ///< 1-DoF rotation about a unit axis fixed in the joint frame, nq = nv = 1.
};

/// How a Jacobian, velocity or drift term of a frame F is expressed.
enum class ReferenceFrame : std::uint8_t {
  kWorldAligned,  ///< axes of W, linear part = velocity of F's origin (d/dt p_WF).
  kLocal,         ///< axes of F, linear part = velocity of F's origin expressed in F.
};

/// A frame rigidly attached to a body (a foot, the IMU, a merged fixed link, the base).
struct Frame {
  std::string name;
  int body = -1;                                    ///< -1: attached to the world.
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();  ///< orientation in the body frame
  Eigen::Vector3d p_BF = Eigen::Vector3d::Zero();      ///< origin in the body frame [m]
};

struct Model {
  int nq = 0;
  int nv = 0;
  int nbodies = 0;
  bool floating_base = false;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< in W [m/s^2]

  // ---- per body i (size nbodies) ----
  std::vector<std::string> body_names;
  std::vector<std::string> joint_names;  ///< joint connecting body i to its parent
  std::vector<int> parent;               ///< parent[i] < i, -1 = world
  std::vector<JointType> joint_type;
  std::vector<int> q_index;              ///< first index of body i's joint in q
  std::vector<int> v_index;              ///< first index of body i's joint in v
  std::vector<int> joint_nv;             ///< 6 (free) or 1 (revolute)
  std::vector<Eigen::Matrix3d> R_PJ;     ///< joint frame in parent body frame at q = 0
  std::vector<Eigen::Vector3d> p_PJ;
  std::vector<Eigen::Vector3d> axis;     ///< revolute axis, unit, in the joint frame
  // Precomputed for revolute joints: R_PJ Rot(axis, q) = R_PJ + sin q K1 + (1 - cos q) K2.
  std::vector<Eigen::Matrix3d> K1;       ///< R_PJ [axis]x
  std::vector<Eigen::Matrix3d> K2;       ///< R_PJ [axis]x^2
  std::vector<double> mass;              ///< [kg], including merged fixed links
  std::vector<Eigen::Vector3d> com;      ///< centre of mass in the body frame [m]
  std::vector<Eigen::Matrix3d> I_com;    ///< rotational inertia about com, body axes [kg m^2]

  // ---- per degree of freedom k (size nv) ----
  std::vector<int> dof_parent;  ///< previous dof on the path to the root (-1 none): the
                                ///< sparsity pattern of M (M(j,k) != 0 only on these paths)
  std::vector<int> dof_body;    ///< body the dof belongs to
  /// Ancestors of dof k, nearest first: dof_path[dof_path_offset[k] .. dof_path_offset[k+1]).
  /// The ancestors of the i-th entry are the entries after it (a flat, chase-free dof_parent).
  std::vector<int> dof_path;
  std::vector<int> dof_path_offset;  ///< size nv + 1

  // ---- fixed frames ----
  std::vector<Frame> frames;    ///< one per URDF link (moving or merged) plus any added

  double total_mass = 0.0;

  /// Index of a frame / body / joint by name; throws std::invalid_argument if absent.
  [[nodiscard]] int frame_id(std::string_view name) const;
  [[nodiscard]] int body_id(std::string_view name) const;
  /// Index in v of the (1-DoF) joint called `name`; throws if absent or not revolute.
  [[nodiscard]] int joint_v_index(std::string_view name) const;
  /// Index in q of the (1-DoF) joint called `name`; throws if absent or not revolute.
  [[nodiscard]] int joint_q_index(std::string_view name) const;
};

}  // namespace legd::dynamics
