// The URDF front end: what it builds from good files, and the errors for bad ones.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "legd/dynamics/configuration.hpp"
#include "legd/dynamics/kinematics.hpp"
#include "test_models.hpp"

namespace legd::dynamics {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string error_of(const std::string& file, UrdfOptions opt = {}) {
  try {
    (void)model_from_urdf_file(test::fixture(file), opt);
  } catch (const UrdfError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Urdf, QuadrupedFixtureTopologyAndJointOrder) {
  const Model m = model_from_urdf_file(test::fixture("quadruped.urdf"));
  EXPECT_TRUE(m.floating_base);
  EXPECT_EQ(m.nq, 19);
  EXPECT_EQ(m.nv, 18);
  EXPECT_EQ(m.nbodies, 13);
  for (int i = 0; i < m.nbodies; ++i) EXPECT_LT(m.parent[static_cast<std::size_t>(i)], i);
  // depth first, siblings in file order: LF, RF, LH, RH, each HAA, HFE, KFE
  const char* legs[] = {"LF", "RF", "LH", "RH"};
  const char* joints[] = {"HAA", "HFE", "KFE"};
  int k = 6;
  for (const char* leg : legs) {
    for (const char* j : joints) {
      EXPECT_EQ(m.joint_v_index(std::string(leg) + "_" + j), k);
      EXPECT_EQ(m.joint_q_index(std::string(leg) + "_" + j), k + 1);
      ++k;
    }
  }
  // fixed links became frames of the body they hang from; no body for them
  EXPECT_EQ(m.frames[static_cast<std::size_t>(m.frame_id("LF_FOOT"))].body, m.body_id("LF_SHANK"));
  EXPECT_EQ(m.frames[static_cast<std::size_t>(m.frame_id("imu_link"))].body, m.body_id("base"));
  EXPECT_EQ(m.frames[static_cast<std::size_t>(m.frame_id("base"))].body, 0);
  EXPECT_THROW((void)m.body_id("LF_FOOT"), std::invalid_argument);
  // imu_link's 0.12 kg merged into the base
  EXPECT_NEAR(m.mass[0], 16.794 + 0.12, 1e-12);
  EXPECT_NEAR(m.total_mass, 16.794 + 0.12 + 4 * (1.4246 + 1.635 + 0.3474), 1e-12);
  // the tilted knee axis is normalised
  EXPECT_NEAR(m.axis[static_cast<std::size_t>(m.body_id("LF_SHANK"))].norm(), 1.0, 1e-15);
}

TEST(Urdf, FootPositionAtZeroMatchesHandComputation) {
  // Fixed-base arm: tool frame at q = 0 from the URDF origins composed by hand.
  const Model m = model_from_urdf_file(test::fixture("arm.urdf"), UrdfOptions{false});
  EXPECT_FALSE(m.floating_base);
  EXPECT_EQ(m.nq, 4);
  EXPECT_EQ(m.nv, 4);
  Data d(m);
  forward_kinematics(m, d, neutral(m));
  const auto rpy = [](double r, double p, double y) {
    return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX())).toRotationMatrix();
  };
  struct X { Eigen::Matrix3d R; Eigen::Vector3d p; };
  const X chain[] = {{rpy(0.1, 0.2, -0.3), {0.1, -0.2, 0.3}}, {rpy(0, 0, 0.4), {0, 0, 0.1}},
                     {rpy(0.5, 0, 0), {0.02, 0, 0.2}},       {rpy(0, 0.1, 0.2), {0.3, 0.01, 0}},
                     {rpy(-0.2, 0, 0), {0.25, 0, 0}},        {rpy(0, 1.5707963267948966, 0), {0.08, 0.01, -0.02}}};
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const X& x : chain) {
    p = p + R * x.p;
    R = R * x.R;
  }
  const auto f = static_cast<std::size_t>(m.frame_id("tool"));
  EXPECT_LT((d.p_WF[f] - p).norm(), 1e-15);
  EXPECT_LT((d.R_WF[f] - R).norm(), 1e-15);
  // the mount (welded to the world) is a world frame
  EXPECT_EQ(m.frames[static_cast<std::size_t>(m.frame_id("mount"))].body, -1);
}

TEST(Urdf, AnymalBNominalStanceMatchesRobotFacts) {
  // shared/robot/anymal-b.md: HAA 0, |HFE| 0.4, |KFE| 0.8 (front +/-, hind -/+) puts the feet
  // at about (+-0.460, +-0.246) and the contact about 0.495 m below the base; 30.42 kg.
  if (!test::anymal_available()) GTEST_SKIP() << "config/robot/anymal_b.urdf not present";
  const Model m = model_from_urdf_file(test::anymal_path());
  EXPECT_EQ(m.nq, 19);
  EXPECT_EQ(m.nv, 18);
  EXPECT_NEAR(m.total_mass, 30.42, 0.01);
  Eigen::VectorXd q = neutral(m);
  for (const std::string leg : {"LF", "RF", "LH", "RH"}) {
    const bool front = leg[1] == 'F';
    q[m.joint_q_index(leg + "_HFE")] = front ? 0.4 : -0.4;
    q[m.joint_q_index(leg + "_KFE")] = front ? -0.8 : 0.8;
  }
  Data d(m);
  forward_kinematics(m, d, q);
  int k = 6;
  for (const std::string leg : {"LF", "RF", "LH", "RH"}) {
    const Eigen::Vector3d p = d.p_WF[static_cast<std::size_t>(m.frame_id(leg + "_FOOT"))];
    EXPECT_NEAR(p.x(), leg[1] == 'F' ? 0.460 : -0.460, 0.002) << leg;
    EXPECT_NEAR(p.y(), leg[0] == 'L' ? 0.246 : -0.246, 0.002) << leg;
    EXPECT_NEAR(p.z() - (0.031 - 0.02325), -0.495, 0.002) << leg;  // sphere bottom, approx.
    EXPECT_EQ(m.joint_v_index(leg + "_HAA"), k);
    k += 3;
  }
  EXPECT_NO_THROW((void)m.frame_id("imu_link"));
}

TEST(Urdf, MissingInertiaIsRefused) {
  EXPECT_THAT(error_of("missing_inertia.urdf"),
              AllOf(HasSubstr("missing_inertia.urdf"), HasSubstr("'thigh'"), HasSubstr("'hip'"),
                    HasSubstr("no mass"), HasSubstr("<inertial>")));
}

TEST(Urdf, UnknownJointTypeIsRefused) {
  EXPECT_THAT(error_of("unknown_joint_type.urdf"),
              AllOf(HasSubstr("unknown_joint_type.urdf"), HasSubstr("joint 'hip'"),
                    HasSubstr("unknown type 'hinge'")));
}

TEST(Urdf, UnsupportedJointTypeIsRefused) {
  EXPECT_THAT(error_of("prismatic_joint.urdf"),
              AllOf(HasSubstr("joint 'slider'"), HasSubstr("'prismatic'"), HasSubstr("does not support")));
}

TEST(Urdf, DisconnectedLinkIsRefused) {
  EXPECT_THAT(error_of("disconnected_link.urdf"),
              AllOf(HasSubstr("disconnected_link.urdf"), HasSubstr("one tree"), HasSubstr("'spare_wheel'")));
}

TEST(Urdf, JointWithoutAxisIsRefused) {
  EXPECT_THAT(error_of("joint_without_axis.urdf"),
              AllOf(HasSubstr("joint 'knee'"), HasSubstr("no <axis")));
}

TEST(Urdf, ZeroAxisIsRefused) {
  EXPECT_THAT(error_of("zero_axis.urdf"), AllOf(HasSubstr("joint 'hip'"), HasSubstr("zero")));
}

TEST(Urdf, MissingFileAndBrokenXmlAreRefused) {
  EXPECT_THAT(error_of("does_not_exist.urdf"), HasSubstr("cannot open"));
  EXPECT_THROW((void)model_from_urdf_string("<robot name='x'><link name='a'></robot>"), UrdfError);
}

TEST(Urdf, MassFromFixedChildMakesAMovingLinkValid) {
  // A link without <inertial> is fine if a link fixed to it carries the mass.
  const std::string xml = R"(<robot name="r">
    <link name="base"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <link name="thigh"/>
    <joint name="m" type="fixed"><parent link="thigh"/><child link="thigh_mass"/><origin xyz="0 0 -0.1"/></joint>
    <link name="thigh_mass"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  </robot>)";
  const Model m = model_from_urdf_string(xml);
  EXPECT_NEAR(m.mass[1], 1.0, 1e-15);
  EXPECT_LT((m.com[1] - Eigen::Vector3d(0, 0, -0.1)).norm(), 1e-15);
}

TEST(Builder, RejectsBadInput) {
  ModelBuilder b("base", true, LinkInertia{1.0, Eigen::Vector3d::Zero(), 0.01 * Eigen::Matrix3d::Identity()});
  const LinkInertia in{1.0, Eigen::Vector3d::Zero(), 0.01 * Eigen::Matrix3d::Identity()};
  EXPECT_THROW(b.add_revolute("j", "nope", "l", Transform{}, Eigen::Vector3d::UnitX(), in), std::invalid_argument);
  EXPECT_THROW(b.add_revolute("j", "base", "l", Transform{}, Eigen::Vector3d::Zero(), in), std::invalid_argument);
  b.add_revolute("j", "base", "l", Transform{}, Eigen::Vector3d::UnitX(), in);
  EXPECT_THROW(b.add_revolute("j2", "base", "l", Transform{}, Eigen::Vector3d::UnitX(), in), std::invalid_argument);
  EXPECT_THROW(b.add_revolute("j", "base", "l3", Transform{}, Eigen::Vector3d::UnitX(), in), std::invalid_argument);
  LinkInertia bad = in;
  bad.I_com(0, 0) = -1.0;
  b.add_revolute("k", "l", "m", Transform{}, Eigen::Vector3d::UnitY(), bad);
  EXPECT_THROW((void)b.build(), std::invalid_argument);
}

}  // namespace
}  // namespace legd::dynamics
