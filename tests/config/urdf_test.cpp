// config/robot/anymal_b.urdf against the robot facts (shared/robot/anymal-b.md): its
// structure and names, its mass, the mirroring of the legs, the nominal stance, and that
// urdfdom and MuJoCo 2.2 both load it and agree on the kinematics.

#include "legd/testing/paths.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <array>
#include <map>
#include <memory>
#include <string>

namespace {

const std::array<std::string, 4> kLegs = {"LF", "RF", "LH", "RH"};

std::string urdf_path() { return legd::testing::source_path("config/robot/anymal_b.urdf").string(); }

urdf::ModelInterfaceSharedPtr load() {
  auto model = urdf::parseURDFFile(urdf_path());
  if (!model) {
    ADD_FAILURE() << "urdfdom cannot parse " << urdf_path();
  }
  return model;
}

bool front(const std::string& leg) { return leg[1] == 'F'; }
bool left(const std::string& leg) { return leg[0] == 'L'; }

// The nominal stance of the facts: HAA 0; front HFE +0.4, KFE -0.8; hind HFE -0.4, KFE +0.8.
double nominal(const std::string& joint) {
  const std::string leg = joint.substr(0, 2);
  if (joint.ends_with("_HFE")) return front(leg) ? 0.4 : -0.4;
  if (joint.ends_with("_KFE")) return front(leg) ? -0.8 : 0.8;
  return 0.0;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

// X_BL: the pose of link L in the base frame, at the joint positions q(joint name).
template <class Q>
Eigen::Isometry3d link_pose(const urdf::ModelInterface& model, const std::string& link, Q q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (auto l = model.getLink(link); l && l->parent_joint; l = l->getParent()) {
    const urdf::Joint& j = *l->parent_joint;
    Eigen::Isometry3d X_PC = to_eigen(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      X_PC.rotate(Eigen::AngleAxisd(q(j.name), axis));
    }
    X = X_PC * X;
  }
  return X;
}

TEST(RobotUrdf, StructureAndNames) {
  auto model = load();
  ASSERT_TRUE(model);
  EXPECT_EQ(model->getRoot()->name, "base");
  EXPECT_EQ(model->links_.size(), 2u + 4u * 4u);   // base, imu_link, 4 x (HIP..FOOT)
  EXPECT_EQ(model->joints_.size(), 1u + 4u * 4u);  // imu_joint, 4 x (3 movable + foot)

  int movable = 0;
  for (const auto& [name, joint] : model->joints_) {
    if (joint->type != urdf::Joint::FIXED) ++movable;
  }
  EXPECT_EQ(movable, 12);

  auto imu = model->getJoint("imu_joint");
  ASSERT_TRUE(imu);
  EXPECT_EQ(imu->type, urdf::Joint::FIXED);
  EXPECT_EQ(imu->parent_link_name, "base");
  EXPECT_EQ(imu->child_link_name, "imu_link");

  const std::array<std::array<std::string, 3>, 3> chain = {{
      {"HAA", "", "HIP"}, {"HFE", "HIP", "THIGH"}, {"KFE", "THIGH", "SHANK"}}};
  for (const std::string& leg : kLegs) {
    for (const auto& [jname, parent, child] : chain) {
      SCOPED_TRACE(leg + "_" + jname);
      auto j = model->getJoint(leg + "_" + jname);
      ASSERT_TRUE(j);
      EXPECT_EQ(j->type, urdf::Joint::REVOLUTE);
      EXPECT_EQ(j->parent_link_name, parent.empty() ? "base" : leg + "_" + parent);
      EXPECT_EQ(j->child_link_name, leg + "_" + child);
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      EXPECT_EQ(axis, jname == "HAA" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
      ASSERT_TRUE(j->limits);
      EXPECT_DOUBLE_EQ(j->limits->lower, -9.42);
      EXPECT_DOUBLE_EQ(j->limits->upper, 9.42);
      EXPECT_DOUBLE_EQ(j->limits->effort, 40.0);
      EXPECT_DOUBLE_EQ(j->limits->velocity, 15.0);
    }
    auto foot = model->getJoint(leg + "_FOOT_FIXED");
    ASSERT_TRUE(foot);
    EXPECT_EQ(foot->type, urdf::Joint::FIXED);
    EXPECT_EQ(foot->parent_link_name, leg + "_SHANK");
    EXPECT_EQ(foot->child_link_name, leg + "_FOOT");
  }
}

TEST(RobotUrdf, TotalMassIsTheFacts) {
  auto model = load();
  ASSERT_TRUE(model);
  double mass = 0.0;
  for (const auto& [name, link] : model->links_) {
    if (link->inertial) mass += link->inertial->mass;
  }
  EXPECT_NEAR(mass, 30.42, 0.005);  // 16.794 + 4 * (1.4246 + 1.635 + 0.3474) = 30.422
}

TEST(RobotUrdf, InertiasArePhysical) {
  auto model = load();
  ASSERT_TRUE(model);
  for (const auto& [name, link] : model->links_) {
    SCOPED_TRACE(name);
    if (!link->inertial) continue;
    const urdf::Inertial& in = *link->inertial;
    EXPECT_GT(in.mass, 0.0);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(p.minCoeff(), 0.0);
    // Principal moments of a real body satisfy the triangle inequality.
    EXPECT_GE(p(0) + p(1), p(2));
  }
}

TEST(RobotUrdf, FootFramesCarryNoMassAndTheContactSphere) {
  auto model = load();
  ASSERT_TRUE(model);
  for (const std::string& leg : kLegs) {
    SCOPED_TRACE(leg);
    auto foot = model->getLink(leg + "_FOOT");
    ASSERT_TRUE(foot);
    EXPECT_FALSE(foot->inertial);
    ASSERT_EQ(foot->collision_array.size(), 1u);
    const urdf::Collision& c = *foot->collision_array[0];
    ASSERT_TRUE(c.geometry);
    ASSERT_EQ(c.geometry->type, urdf::Geometry::SPHERE);
    EXPECT_DOUBLE_EQ(static_cast<const urdf::Sphere&>(*c.geometry).radius, 0.031);
    EXPECT_DOUBLE_EQ(c.origin.position.x, 0.0);
    EXPECT_DOUBLE_EQ(c.origin.position.y, 0.0);
    EXPECT_DOUBLE_EQ(c.origin.position.z, 0.02325);
  }
}

// Each leg is LF mirrored: y flips on the right, x flips at the hind; the inertia's
// products flip with them (Ixy with either, Ixz with x, Iyz with y).
TEST(RobotUrdf, LegsMirrorTheLeftFront) {
  auto model = load();
  ASSERT_TRUE(model);
  for (const std::string& leg : kLegs) {
    SCOPED_TRACE(leg);
    const double sx = front(leg) ? 1.0 : -1.0;
    const double sy = left(leg) ? 1.0 : -1.0;
    for (const std::string part : {"HAA", "HFE", "KFE", "FOOT_FIXED"}) {
      const auto& a = model->getJoint("LF_" + part)->parent_to_joint_origin_transform.position;
      const auto& b = model->getJoint(leg + "_" + part)->parent_to_joint_origin_transform.position;
      EXPECT_DOUBLE_EQ(b.x, sx * a.x) << part;
      EXPECT_DOUBLE_EQ(b.y, sy * a.y) << part;
      EXPECT_DOUBLE_EQ(b.z, a.z) << part;
    }
    for (const std::string part : {"HIP", "THIGH", "SHANK"}) {
      const urdf::Inertial& a = *model->getLink("LF_" + part)->inertial;
      const urdf::Inertial& b = *model->getLink(leg + "_" + part)->inertial;
      EXPECT_DOUBLE_EQ(b.mass, a.mass) << part;
      EXPECT_DOUBLE_EQ(b.origin.position.x, sx * a.origin.position.x) << part;
      EXPECT_DOUBLE_EQ(b.origin.position.y, sy * a.origin.position.y) << part;
      EXPECT_DOUBLE_EQ(b.origin.position.z, a.origin.position.z) << part;
      EXPECT_DOUBLE_EQ(b.ixx, a.ixx) << part;
      EXPECT_DOUBLE_EQ(b.iyy, a.iyy) << part;
      EXPECT_DOUBLE_EQ(b.izz, a.izz) << part;
      EXPECT_DOUBLE_EQ(b.ixy, sx * sy * a.ixy) << part;
      EXPECT_DOUBLE_EQ(b.ixz, sx * a.ixz) << part;
      EXPECT_DOUBLE_EQ(b.iyz, sy * a.iyz) << part;
    }
  }
}

// The facts: the nominal stance puts the feet at about (+-0.460, +-0.246) and the foot
// contact about 0.495 m below the base origin. The contact point is 0.031 - 0.02325 below
// the foot frame (the sphere's bottom when the shank is level with the base).
TEST(RobotUrdf, NominalStanceFeetWhereTheFactsSay) {
  auto model = load();
  ASSERT_TRUE(model);
  const double contact_below_foot_frame = 0.031 - 0.02325;
  for (const std::string& leg : kLegs) {
    SCOPED_TRACE(leg);
    const Eigen::Vector3d p_BF = link_pose(*model, leg + "_FOOT", nominal).translation();
    EXPECT_NEAR(p_BF.x(), (front(leg) ? 1 : -1) * 0.460, 0.003);
    EXPECT_NEAR(p_BF.y(), (left(leg) ? 1 : -1) * 0.246, 0.003);
    EXPECT_NEAR(p_BF.z() - contact_below_foot_frame, -0.495, 0.003);
  }
}

// ANYmal B's "X" stance: front knees point backwards, hind knees forwards (towards the
// body's centre), so the knee lies behind the hip on the front legs, ahead on the hind.
TEST(RobotUrdf, NominalStanceKneesPointInwards) {
  auto model = load();
  ASSERT_TRUE(model);
  for (const std::string& leg : kLegs) {
    SCOPED_TRACE(leg);
    const double hip_x = link_pose(*model, leg + "_THIGH", nominal).translation().x();
    const double knee_x = link_pose(*model, leg + "_SHANK", nominal).translation().x();
    const double foot_x = link_pose(*model, leg + "_FOOT", nominal).translation().x();
    if (front(leg)) {
      EXPECT_LT(knee_x, hip_x - 0.05);
      EXPECT_GT(foot_x, knee_x);
    } else {
      EXPECT_GT(knee_x, hip_x + 0.05);
      EXPECT_LT(foot_x, knee_x);
    }
  }
}

// ---- MuJoCo 2.2 ------------------------------------------------------------------------

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

TEST(RobotUrdfMujoco, LoadsWithFootFramesAndTheFactsMass) {
  char error[1024] = "";
  std::unique_ptr<mjModel, MjDeleter> m(
      mj_loadXML(urdf_path().c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(m) << error;
  // world + base + imu_link + 4 x (HIP, THIGH, SHANK, FOOT): fusestatic="false" keeps
  // the fixed children as bodies.
  EXPECT_EQ(m->nbody, 19);
  EXPECT_EQ(m->njnt, 12);
  EXPECT_EQ(m->nq, 12);
  EXPECT_EQ(m->ngeom, 4);  // the foot spheres; no visuals
  // inertiafromgeom="false": the foot spheres add no mass.
  EXPECT_NEAR(mj_getTotalmass(m.get()), 30.422, 1e-9);
  for (const std::string& leg : kLegs) {
    const int foot = mj_name2id(m.get(), mjOBJ_BODY, (leg + "_FOOT").c_str());
    ASSERT_GE(foot, 0) << leg;
    EXPECT_EQ(m->body_mass[foot], 0.0);
    for (const std::string j : {"_HAA", "_HFE", "_KFE"}) {
      const int id = mj_name2id(m.get(), mjOBJ_JOINT, (leg + j).c_str());
      ASSERT_GE(id, 0) << leg << j;
      EXPECT_EQ(m->jnt_type[id], mjJNT_HINGE);
    }
  }
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "imu_link"), 0);
}

TEST(RobotUrdfMujoco, KinematicsAgreeWithUrdfdom) {
  char error[1024] = "";
  std::unique_ptr<mjModel, MjDeleter> m(
      mj_loadXML(urdf_path().c_str(), nullptr, error, sizeof error));
  ASSERT_TRUE(m) << error;
  std::unique_ptr<mjData, MjDeleter> d(mj_makeData(m.get()));
  auto model = load();
  ASSERT_TRUE(model);

  for (int j = 0; j < m->njnt; ++j) {
    d->qpos[m->jnt_qposadr[j]] = nominal(mj_id2name(m.get(), mjOBJ_JOINT, j));
  }
  mj_kinematics(m.get(), d.get());
  // MuJoCo roots the URDF's base at the world origin with identity pose.
  for (const std::string& leg : kLegs) {
    for (const std::string link : {"_HIP", "_THIGH", "_SHANK", "_FOOT"}) {
      SCOPED_TRACE(leg + link);
      const int b = mj_name2id(m.get(), mjOBJ_BODY, (leg + link).c_str());
      ASSERT_GE(b, 0);
      const Eigen::Vector3d mj(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      const Eigen::Vector3d ours = link_pose(*model, leg + link, nominal).translation();
      EXPECT_LT((mj - ours).norm(), 1e-9) << mj.transpose() << " vs " << ours.transpose();
    }
  }
}

}  // namespace
