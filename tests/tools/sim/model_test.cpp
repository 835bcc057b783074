// The MuJoCo model generated from config/robot/anymal_b.urdf: sizes, mass, joint order
// by name, kinematics, contact geometry, ground slope, bad input.

#include "legd/sim/model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "legd/testing/paths.hpp"

namespace legd::sim {
namespace {

ModelParams params() {
  ModelParams p;
  p.urdf = legd::testing::source_path("config/robot/anymal_b.urdf");
  return p;
}

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

TEST(SimModel, FloatingBaseSizesAndMass) {
  const BuiltModel built = build_model(params());
  const mjModel* m = built.model.get();
  EXPECT_EQ(m->nq, 19);
  EXPECT_EQ(m->nv, 18);
  EXPECT_EQ(m->njnt, 13);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(m->body_parentid[m->jnt_bodyid[0]], 0);  // the free joint moves the root body
  EXPECT_STREQ(mj_id2name(m, mjOBJ_BODY, m->jnt_bodyid[0]), "base");
  // 16.794 + 4 (1.4246 + 1.635 + 0.3474): no mass from the added geoms, site or payload.
  EXPECT_NEAR(mj_getTotalmass(m), 30.422, 1e-9);
  EXPECT_EQ(m->body_mass[built.index.payload_body], 0.0);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.0005);
  EXPECT_EQ(m->nsensordata, 10);
}

TEST(SimModel, InertiasKeepTheUrdfsPrecision) {
  // The MJCF text MuJoCo saves has ~6 digits; the builder restores the URDF's numbers.
  // Rebuild the inertia tensors about the COM in the body axes and compare with the URDF:
  // MuJoCo's own eigen-decomposition is good to ~1e-10, the 6-digit text to ~5e-7.
  const BuiltModel built = build_model(params());
  const mjModel* m = built.model.get();
  struct Expected {
    const char* body;
    double ixx, iyy, izz, ixy, ixz, iyz;
  };
  const Expected cases[] = {{"base", 0.2174, 0.6394, 0.6241, -0.0013, -0.0023, -0.0014},
                            {"RH_THIGH", 0.01204, 0.01206, 0.00249, 0.00007, -0.00029, 0.00141}};
  for (const Expected& e : cases) {
    const int b = mj_name2id(m, mjOBJ_BODY, e.body);
    ASSERT_GE(b, 0);
    mjtNum r[9];
    mju_quat2Mat(r, m->body_iquat + 4 * b);
    const double* d = m->body_inertia + 3 * b;
    auto entry = [&](int i, int j) {
      double v = 0.0;
      for (int k = 0; k < 3; ++k) v += r[3 * i + k] * d[k] * r[3 * j + k];
      return v;
    };
    EXPECT_NEAR(entry(0, 0), e.ixx, 1e-9) << e.body;
    EXPECT_NEAR(entry(1, 1), e.iyy, 1e-9) << e.body;
    EXPECT_NEAR(entry(2, 2), e.izz, 1e-9) << e.body;
    EXPECT_NEAR(entry(0, 1), e.ixy, 1e-9) << e.body;
    EXPECT_NEAR(entry(0, 2), e.ixz, 1e-9) << e.body;
    EXPECT_NEAR(entry(1, 2), e.iyz, 1e-9) << e.body;
  }
  EXPECT_NEAR(m->body_subtreemass[built.index.base_body], 30.422, 1e-12);
}

TEST(SimModel, JointOrderIsFoundByName) {
  const ModelParams p = params();
  const BuiltModel built = build_model(p);
  const mjModel* m = built.model.get();
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int id = built.index.joint_id[j];
    EXPECT_EQ(p.joint_order[j], mj_id2name(m, mjOBJ_JOINT, id));
    EXPECT_EQ(built.index.qpos_adr[j], m->jnt_qposadr[id]);
    EXPECT_EQ(built.index.dof_adr[j], m->jnt_dofadr[id]);
    // Our URDF lists the legs in legd's order, so MuJoCo's tree order is ours too.
    EXPECT_EQ(built.index.qpos_adr[j], 7 + static_cast<int>(j));
    EXPECT_EQ(built.index.dof_adr[j], 6 + static_cast<int>(j));
  }
  // A shuffled joint order is followed, not assumed.
  ModelParams shuffled = p;
  std::swap(shuffled.joint_order[0], shuffled.joint_order[11]);
  const BuiltModel other = build_model(shuffled);
  EXPECT_EQ(other.index.qpos_adr[0], 18);
  EXPECT_EQ(other.index.qpos_adr[11], 7);
}

TEST(SimModel, KinematicsMatchTheRobotDescription) {
  const BuiltModel built = build_model(params());
  const mjModel* m = built.model.get();
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m));
  mj_resetData(m, d.get());  // base at the origin, identity, q = 0
  mj_kinematics(m, d.get());
  // Foot frames at q = 0: HAA + HFE + KFE + foot offsets of shared/robot/anymal-b.md.
  const double x = 0.277 + 0.0635 + 0.1;
  const double y = 0.116 + 0.041 + 0.109 - 0.02;
  const double z = -0.25 - 0.32125;
  const double signs[4][2] = {{1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    const double* p = d->xpos + 3 * built.index.foot_body[f];
    EXPECT_NEAR(p[0], signs[f][0] * x, 1e-12) << f;
    EXPECT_NEAR(p[1], signs[f][1] * y, 1e-12) << f;
    EXPECT_NEAR(p[2], z, 1e-12) << f;
    EXPECT_NEAR(d->geom_xpos[3 * built.index.foot_geom[f] + 2], z + 0.02325, 1e-12);
  }
  EXPECT_NEAR(built.index.foot_radius, 0.031, 1e-12);
  // Each leg's joints move its own foot only: LF_KFE (index 2) by 0.5 rad.
  d->qpos[built.index.qpos_adr[2]] = 0.5;
  mj_kinematics(m, d.get());
  EXPECT_GT(std::abs(d->xpos[3 * built.index.foot_body[0]] - x), 0.1);
  EXPECT_NEAR(d->xpos[3 * built.index.foot_body[1]], x, 1e-12);
  // The joint's axis is +y: a positive KFE angle swings the foot backwards (-x).
  EXPECT_LT(d->xpos[3 * built.index.foot_body[0]], x);
}

TEST(SimModel, OnlyFeetAndBaseBoxTouchTheGround) {
  const BuiltModel built = build_model(params());
  const mjModel* m = built.model.get();
  const ModelIndex& idx = built.index;
  int colliding = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    ++colliding;
    EXPECT_EQ(m->geom_condim[g], 3);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * g], 1.0);
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g], 0.005);
  }
  EXPECT_EQ(colliding, 14);  // 4 spheres, 8 leg capsules, the base box, the floor
  // Robot geoms collide with the floor only, never with each other.
  for (int g : idx.foot_geom) {
    EXPECT_TRUE(m->geom_contype[g] & m->geom_conaffinity[idx.floor_geom]);
    EXPECT_FALSE(m->geom_contype[g] & m->geom_conaffinity[idx.base_geom]);
    EXPECT_FALSE(m->geom_contype[g] & m->geom_conaffinity[g]);
  }
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);

  ModelParams no_box = params();
  no_box.contact.base_collision = false;
  no_box.contact.leg_collision = false;
  const BuiltModel feet_only = build_model(no_box);
  EXPECT_EQ(feet_only.index.base_geom, -1);
  EXPECT_EQ(feet_only.index.shank_geom[0], -1);
  int feet_colliding = 0;
  for (int g = 0; g < feet_only.model->ngeom; ++g)
    feet_colliding += feet_only.model->geom_contype[g] != 0 ? 1 : 0;
  EXPECT_EQ(feet_colliding, 4);
}

TEST(SimModel, GroundSlopeAndFriction) {
  ModelParams p = params();
  p.ground.slope = 30.0 * std::numbers::pi / 180.0;
  p.ground.slope_axis = Eigen::Vector3d(0.0, 2.0, 0.0);  // normalised by the builder
  p.ground.friction = 0.22;
  const BuiltModel built = build_model(p);
  const mjModel* m = built.model.get();
  std::unique_ptr<mjData, DataDeleter> d(mj_makeData(m));
  mj_forward(m, d.get());
  // The plane's normal is its frame's z axis (third column of geom_xmat).
  const double* r = d->geom_xmat + 9 * built.index.floor_geom;
  EXPECT_NEAR(r[2], std::sin(p.ground.slope), 1e-12);
  EXPECT_NEAR(r[5], 0.0, 1e-12);
  EXPECT_NEAR(r[8], std::cos(p.ground.slope), 1e-12);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * built.index.floor_geom], 0.22);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * built.index.foot_geom[2]], 0.22);
}

TEST(SimModel, BadInputIsRejectedWithTheReason) {
  ModelParams p = params();
  p.urdf = "/nonexistent/robot.urdf";
  EXPECT_THROW(build_model(p), std::invalid_argument);
  p = params();
  p.joint_order[4] = "RF_NOPE";
  try {
    build_model(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RF_NOPE"), std::string::npos) << e.what();
  }
  p = params();
  p.foot_bodies[1] = "RF_SHANK";  // a body without a sphere
  EXPECT_THROW(build_model(p), std::invalid_argument);
  p = params();
  p.timestep = 0.0;
  EXPECT_THROW(build_model(p), std::invalid_argument);
}

}  // namespace
}  // namespace legd::sim
