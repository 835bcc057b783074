#include "legd/sim/model.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace legd::sim {
namespace {

constexpr const char* kFreeJoint = "legd_base_free";
constexpr const char* kBaseGeom = "legd_base_box";
constexpr const char* kFloorGeom = "legd_floor";
constexpr const char* kImuSite = "legd_imu";
constexpr const char* kPayloadBody = "legd_payload";
constexpr const char* kAccSensor = "legd_imu_acc";
constexpr const char* kGyroSensor = "legd_imu_gyro";
constexpr const char* kQuatSensor = "legd_imu_quat";

std::string thigh_geom_name(std::size_t leg) { return "legd_thigh_" + std::to_string(leg); }
std::string shank_geom_name(std::size_t leg) { return "legd_shank_" + std::to_string(leg); }

// A capsule of one leg segment, in the frame of the body it belongs to.
struct LegCapsule {
  std::string body;
  std::string name;
  Eigen::Vector3d from, to;
  double radius;
};

// A temporary file that is removed when this goes out of scope.
class TempFile {
 public:
  TempFile() {
    std::string pattern = (std::filesystem::temp_directory_path() / "legd_sim_XXXXXX.xml");
    const int fd = ::mkstemps(pattern.data(), 4);
    if (fd < 0) throw std::runtime_error("legd::sim: cannot create a temporary file");
    ::close(fd);
    path_ = pattern;
  }
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

ModelPtr load(const std::string& file, const std::string& what) {
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) throw std::runtime_error("legd::sim: cannot load " + what + ": " + error);
  return ModelPtr(m);
}

int require_id(const mjModel* m, int type, const std::string& name, const char* kind) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::invalid_argument(std::string("legd::sim: the model has no ") + kind +
                                          " named '" + name + "'");
  return id;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string fmt(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i > 0) s += ' ';
    s += fmt(v[i]);
  }
  return s;
}

// Pose of `body` relative to `root` in a fixed-base model, through welded bodies only.
void welded_pose(const mjModel* m, int root, int body, Eigen::Vector3d& p,
                 Eigen::Vector4d& quat) {
  mjtNum pos[3] = {0, 0, 0};
  mjtNum q[4] = {1, 0, 0, 0};
  for (int b = body; b != root; b = m->body_parentid[b]) {
    if (b == 0) throw std::invalid_argument("legd::sim: the IMU body is not below the base");
    if (m->body_jntnum[b] != 0)
      throw std::invalid_argument("legd::sim: the IMU body is not welded to the base");
    // X_parent,b * X_b,imu
    mjtNum rotated[3];
    mju_rotVecQuat(rotated, pos, m->body_quat + 4 * b);
    for (int k = 0; k < 3; ++k) pos[k] = m->body_pos[3 * b + k] + rotated[k];
    mjtNum composed[4];
    mju_mulQuat(composed, m->body_quat + 4 * b, q);
    mju_copy4(q, composed);
  }
  p = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  quat = Eigen::Vector4d(q[0], q[1], q[2], q[3]);
}

void insert_after(std::string& text, std::size_t pos, const std::string& what) {
  text.insert(pos, what);
}

// Thigh and shank capsules from the fixed-base model's kinematics: foot -> shank -> thigh.
std::vector<LegCapsule> leg_capsules(const mjModel* m, const ModelParams& p) {
  std::vector<LegCapsule> out;
  if (!p.contact.leg_collision) return out;
  const ContactParams& c = p.contact;
  if (!(c.thigh_radius > 0.0) || !(c.shank_radius > 0.0) || !(c.shank_fraction > 0.0) ||
      !(c.shank_fraction < 1.0))
    throw std::invalid_argument("legd::sim: leg capsule radii must be > 0, fraction in (0, 1)");
  for (std::size_t leg = 0; leg < kNumFeet; ++leg) {
    const int foot = require_id(m, mjOBJ_BODY, p.foot_bodies[leg], "body");
    const int shank = m->body_parentid[foot];
    const int thigh = m->body_parentid[shank];
    if (shank <= 0 || thigh <= 0)
      throw std::invalid_argument("legd::sim: foot '" + p.foot_bodies[leg] +
                                  "' is not two bodies below a thigh");
    // The sphere's centre in the shank frame (the foot body is welded to the shank).
    Eigen::Vector3d centre = Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * foot);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == foot && m->geom_type[g] == mjGEOM_SPHERE) {
        mjtNum rotated[3];
        mju_rotVecQuat(rotated, m->geom_pos + 3 * g, m->body_quat + 4 * foot);
        centre += Eigen::Vector3d(rotated[0], rotated[1], rotated[2]);
      }
    }
    out.push_back({mj_id2name(m, mjOBJ_BODY, thigh), thigh_geom_name(leg), Eigen::Vector3d::Zero(),
                   Eigen::Map<const Eigen::Vector3d>(m->body_pos + 3 * shank), c.thigh_radius});
    out.push_back({mj_id2name(m, mjOBJ_BODY, shank), shank_geom_name(leg), Eigen::Vector3d::Zero(),
                   c.shank_fraction * centre, c.shank_radius});
  }
  return out;
}

std::string edit_mjcf(std::string text, const ModelParams& p, const ModelIndex& fixed,
                      const std::vector<LegCapsule>& capsules) {
  // 1. The compiler must not derive inertia from the collision geoms (the foot spheres
  //    carry no mass in our URDF; the added box, site and payload body none either).
  const std::regex compiler_re(R"(<compiler\b[^>]*>)");
  std::smatch match;
  if (std::regex_search(text, match, compiler_re)) {
    const std::string tag = match.str();
    if (tag.find("inertiafromgeom") == std::string::npos) {
      text.insert(static_cast<std::size_t>(match.position()) + 9, " inertiafromgeom=\"false\"");
    }
  } else {
    const std::size_t root = text.find('>', text.find("<mujoco"));
    if (root == std::string::npos) throw std::runtime_error("legd::sim: MJCF has no root");
    insert_after(text, root + 1, "\n  <compiler inertiafromgeom=\"false\"/>");
  }

  // 2. The root body: free joint, collision box, IMU site, payload body.
  const std::regex base_re("<body\\s+name=\"" + p.base_body + "\"[^>]*>");
  if (!std::regex_search(text, match, base_re) || match.str().ends_with("/>")) {
    throw std::runtime_error("legd::sim: cannot find the body '" + p.base_body +
                             "' in the MJCF saved from the URDF");
  }
  std::string base;
  base += "\n      <freejoint name=\"" + std::string(kFreeJoint) + "\"/>";
  if (p.contact.base_collision) {
    base += "\n      <geom name=\"" + std::string(kBaseGeom) + "\" type=\"box\" size=\"" +
            fmt(p.contact.base_box_half_size) + "\" pos=\"" + fmt(p.contact.base_box_center) +
            "\"/>";
  }
  base += "\n      <site name=\"" + std::string(kImuSite) + "\" pos=\"" + fmt(fixed.p_BI) +
          "\" quat=\"" + fmt(fixed.quat_BI) + "\"/>";
  base += "\n      <body name=\"" + std::string(kPayloadBody) + "\" pos=\"0 0 0\"/>";
  insert_after(text, static_cast<std::size_t>(match.position() + match.length()), base);

  // 2b. Leg capsules, each in its own body.
  for (const LegCapsule& c : capsules) {
    const std::regex body_re("<body\\s+name=\"" + c.body + "\"[^>]*>");
    if (!std::regex_search(text, match, body_re) || match.str().ends_with("/>"))
      throw std::runtime_error("legd::sim: cannot find the body '" + c.body + "' in the MJCF");
    Eigen::Matrix<double, 6, 1> ends;
    ends << c.from, c.to;
    insert_after(text, static_cast<std::size_t>(match.position() + match.length()),
                 "\n      <geom name=\"" + c.name + "\" type=\"capsule\" size=\"" +
                     fmt(c.radius) + "\" fromto=\"" + fmt(ends) + "\"/>");
  }

  // 3. The ground plane (infinite; size z is the rendering grid only).
  const std::size_t world = text.find("<worldbody>");
  if (world == std::string::npos) throw std::runtime_error("legd::sim: MJCF has no worldbody");
  const Eigen::Vector3d axis = p.ground.slope_axis.normalized();
  const double half = 0.5 * p.ground.slope;
  const Eigen::Vector4d quat(std::cos(half), axis.x() * std::sin(half),
                             axis.y() * std::sin(half), axis.z() * std::sin(half));
  insert_after(text, world + std::string("<worldbody>").size(),
               "\n    <geom name=\"" + std::string(kFloorGeom) +
                   "\" type=\"plane\" size=\"0 0 1\" quat=\"" + fmt(quat) + "\"/>");

  // 4. IMU sensors on the site.
  const std::size_t end = text.rfind("</mujoco>");
  if (end == std::string::npos) throw std::runtime_error("legd::sim: MJCF is not closed");
  const std::string site = std::string("\"") + kImuSite + "\"";
  insert_after(text, end,
               std::string("  <sensor>\n") + "    <accelerometer name=\"" + kAccSensor +
                   "\" site=" + site + "/>\n" + "    <gyro name=\"" + kGyroSensor +
                   "\" site=" + site + "/>\n" + "    <framequat name=\"" + kQuatSensor +
                   "\" objtype=\"site\" objname=" + site + "/>\n" + "  </sensor>\n");
  return text;
}

// mj_saveLastXML prints about 6 significant digits. Copy the kinematic and inertial
// numbers back from the model compiled straight from the URDF (matched by name), then let
// MuJoCo recompute what it derives from them.
void restore_precision(const mjModel* from, mjModel* to, const ModelParams& p) {
  for (int b = 1; b < from->nbody; ++b) {
    const int id = mj_name2id(to, mjOBJ_BODY, mj_id2name(from, mjOBJ_BODY, b));
    if (id < 0) throw std::runtime_error("legd::sim: a URDF body is missing from the MJCF");
    mju_copy(to->body_pos + 3 * id, from->body_pos + 3 * b, 3);
    mju_copy(to->body_quat + 4 * id, from->body_quat + 4 * b, 4);
    mju_copy(to->body_ipos + 3 * id, from->body_ipos + 3 * b, 3);
    mju_copy(to->body_iquat + 4 * id, from->body_iquat + 4 * b, 4);
    mju_copy(to->body_inertia + 3 * id, from->body_inertia + 3 * b, 3);
    to->body_mass[id] = from->body_mass[b];
  }
  for (int j = 0; j < from->njnt; ++j) {
    const int id = mj_name2id(to, mjOBJ_JOINT, mj_id2name(from, mjOBJ_JOINT, j));
    if (id < 0) throw std::runtime_error("legd::sim: a URDF joint is missing from the MJCF");
    mju_copy(to->jnt_pos + 3 * id, from->jnt_pos + 3 * j, 3);
    mju_copy(to->jnt_axis + 3 * id, from->jnt_axis + 3 * j, 3);
  }
  for (const std::string& foot : p.foot_bodies) {
    const int b_from = mj_name2id(from, mjOBJ_BODY, foot.c_str());
    const int b_to = mj_name2id(to, mjOBJ_BODY, foot.c_str());
    auto sphere = [](const mjModel* m, int body) {
      for (int g = 0; g < m->ngeom; ++g)
        if (m->geom_bodyid[g] == body && m->geom_type[g] == mjGEOM_SPHERE) return g;
      return -1;
    };
    const int g_from = sphere(from, b_from);
    const int g_to = sphere(to, b_to);
    if (g_from < 0 || g_to < 0) continue;  // reported with the foot checks
    mju_copy(to->geom_pos + 3 * g_to, from->geom_pos + 3 * g_from, 3);
    mju_copy(to->geom_quat + 4 * g_to, from->geom_quat + 4 * g_from, 4);
    mju_copy(to->geom_size + 3 * g_to, from->geom_size + 3 * g_from, 3);
  }
  mjData* d = mj_makeData(to);
  if (d == nullptr) throw std::runtime_error("legd::sim: mj_makeData failed");
  mj_setConst(to, d);
  mj_deleteData(d);
}

void set_contact_parameters(mjModel* m, const ModelParams& p, const ModelIndex& idx) {
  // Nothing collides unless listed: feet and base box (contype 1) touch only the floor
  // (conaffinity 1), never each other (their conaffinity is 0).
  for (int g = 0; g < m->ngeom; ++g) {
    m->geom_contype[g] = 0;
    m->geom_conaffinity[g] = 0;
  }
  auto setup = [&](int g, int contype, int conaffinity) {
    m->geom_contype[g] = contype;
    m->geom_conaffinity[g] = conaffinity;
    m->geom_condim[g] = 3;
    // Mixing takes the maximum of the two geoms' friction: equal values give mu exactly.
    m->geom_friction[3 * g + 0] = p.ground.friction;
    m->geom_friction[3 * g + 1] = 0.005;
    m->geom_friction[3 * g + 2] = 0.0001;
    m->geom_solmix[g] = 1.0;
    m->geom_margin[g] = p.contact.margin;
    m->geom_gap[g] = 0.0;
    for (int k = 0; k < 2; ++k) m->geom_solref[mjNREF * g + k] = p.contact.solref[k];
    for (int k = 0; k < 3; ++k) m->geom_solimp[mjNIMP * g + k] = p.contact.solimp[k];
  };
  setup(idx.floor_geom, 0, 1);
  for (int g : idx.foot_geom) setup(g, 1, 0);
  if (idx.base_geom >= 0) setup(idx.base_geom, 1, 0);
  for (std::size_t leg = 0; leg < kNumFeet; ++leg) {
    if (idx.thigh_geom[leg] >= 0) setup(idx.thigh_geom[leg], 1, 0);
    if (idx.shank_geom[leg] >= 0) setup(idx.shank_geom[leg], 1, 0);
  }
}

}  // namespace

BuiltModel build_model(const ModelParams& p) {
  if (p.joint_order.size() != kNumJoints)
    throw std::invalid_argument("legd::sim: joint_order must name 12 joints");
  if (p.foot_bodies.size() != kNumFeet)
    throw std::invalid_argument("legd::sim: foot_bodies must name 4 bodies");
  if (!(p.timestep > 0.0) || p.timestep > 0.005)
    throw std::invalid_argument("legd::sim: timestep must be in (0, 0.005] s");
  if (!(p.ground.friction > 0.0))
    throw std::invalid_argument("legd::sim: ground friction must be > 0");
  if (!(p.ground.impratio >= 1.0))
    throw std::invalid_argument("legd::sim: ground impratio must be >= 1");
  if (!(p.ground.slope_axis.norm() > 0.0) || !(std::abs(p.ground.slope) < 1.5))
    throw std::invalid_argument("legd::sim: ground slope needs an axis and |slope| < 1.5 rad");
  if (!std::filesystem::is_regular_file(p.urdf))
    throw std::invalid_argument("legd::sim: no URDF at '" + p.urdf.string() + "'");

  // Load the URDF (fixed base) and save MuJoCo's own MJCF of it.
  ModelIndex fixed;
  TempFile saved;
  std::vector<LegCapsule> capsules;
  ModelPtr m0 = load(p.urdf.string(), "URDF '" + p.urdf.string() + "'");
  {
    const int base = require_id(m0.get(), mjOBJ_BODY, p.base_body, "body");
    const int imu = require_id(m0.get(), mjOBJ_BODY, p.imu_body, "body");
    welded_pose(m0.get(), base, imu, fixed.p_BI, fixed.quat_BI);
    capsules = leg_capsules(m0.get(), p);
    char error[1024] = "";
    if (!mj_saveLastXML(saved.path().c_str(), m0.get(), error, sizeof(error)))
      throw std::runtime_error(std::string("legd::sim: mj_saveLastXML failed: ") + error);
  }
  std::string text;
  {
    std::ifstream in(saved.path());
    std::stringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  BuiltModel out;
  out.mjcf = edit_mjcf(text, p, fixed, capsules);
  TempFile edited;
  {
    std::ofstream file(edited.path());
    file << out.mjcf;
    if (!file) throw std::runtime_error("legd::sim: cannot write " + edited.path());
  }
  out.model = load(edited.path(), "the generated MJCF");
  mjModel* m = out.model.get();
  restore_precision(m0.get(), m, p);

  // Index everything by name.
  ModelIndex& idx = out.index;
  idx.p_BI = fixed.p_BI;
  idx.quat_BI = fixed.quat_BI;
  idx.base_body = require_id(m, mjOBJ_BODY, p.base_body, "body");
  idx.imu_site = require_id(m, mjOBJ_SITE, kImuSite, "site");
  idx.payload_body = require_id(m, mjOBJ_BODY, kPayloadBody, "body");
  idx.floor_geom = require_id(m, mjOBJ_GEOM, kFloorGeom, "geom");
  idx.base_geom = p.contact.base_collision ? require_id(m, mjOBJ_GEOM, kBaseGeom, "geom") : -1;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const int id = require_id(m, mjOBJ_JOINT, p.joint_order[j], "joint");
    if (m->jnt_type[id] != mjJNT_HINGE)
      throw std::invalid_argument("legd::sim: joint '" + p.joint_order[j] + "' is not revolute");
    idx.joint_id[j] = id;
    idx.qpos_adr[j] = m->jnt_qposadr[id];
    idx.dof_adr[j] = m->jnt_dofadr[id];
  }
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    const int body = require_id(m, mjOBJ_BODY, p.foot_bodies[f], "body");
    idx.foot_body[f] = body;
    int sphere = -1;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] == body && m->geom_type[g] == mjGEOM_SPHERE) {
        if (sphere >= 0)
          throw std::invalid_argument("legd::sim: foot '" + p.foot_bodies[f] +
                                      "' has more than one sphere");
        sphere = g;
      }
    }
    if (sphere < 0)
      throw std::invalid_argument("legd::sim: foot '" + p.foot_bodies[f] + "' has no sphere");
    idx.foot_geom[f] = sphere;
    if (f == 0) idx.foot_radius = m->geom_size[3 * sphere];
    if (std::abs(m->geom_size[3 * sphere] - idx.foot_radius) > 1e-12)
      throw std::invalid_argument("legd::sim: the foot spheres differ in radius");
  }
  for (std::size_t leg = 0; leg < kNumFeet; ++leg) {
    idx.thigh_geom[leg] = p.contact.leg_collision
                              ? require_id(m, mjOBJ_GEOM, thigh_geom_name(leg), "geom") : -1;
    idx.shank_geom[leg] = p.contact.leg_collision
                              ? require_id(m, mjOBJ_GEOM, shank_geom_name(leg), "geom") : -1;
  }
  const int free_joint = require_id(m, mjOBJ_JOINT, kFreeJoint, "joint");
  if (m->jnt_qposadr[free_joint] != 0 || m->jnt_dofadr[free_joint] != 0)
    throw std::runtime_error("legd::sim: the free joint is not first in qpos");
  idx.acc_adr = m->sensor_adr[require_id(m, mjOBJ_SENSOR, kAccSensor, "sensor")];
  idx.gyro_adr = m->sensor_adr[require_id(m, mjOBJ_SENSOR, kGyroSensor, "sensor")];
  idx.quat_adr = m->sensor_adr[require_id(m, mjOBJ_SENSOR, kQuatSensor, "sensor")];

  // Options: semi-implicit Euler (joint damping is integrated implicitly), elliptic
  // friction cones, Newton solver (MuJoCo's default).
  m->opt.timestep = p.timestep;
  m->opt.gravity[0] = 0.0;
  m->opt.gravity[1] = 0.0;
  m->opt.gravity[2] = -p.gravity;
  m->opt.integrator = mjINT_EULER;
  m->opt.cone = mjCONE_ELLIPTIC;
  m->opt.solver = mjSOL_NEWTON;
  m->opt.impratio = p.ground.impratio;
  set_contact_parameters(m, p, idx);
  return out;
}

}  // namespace legd::sim
