#include "legd/sim/sim_robot.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "legd/config/config.hpp"

namespace legd::sim {
namespace {

template <std::size_t... I>
std::array<SeaDrive, kNumJoints> make_drives(const SimConfig& c, double dt,
                                             std::index_sequence<I...>) {
  return {SeaDrive(c.drives[I], dt)...};
}

// Folded legs for lying on the belly: thighs horizontal, feet above the base box's
// bottom (front HFE +1.6, KFE -2.8; hind mirrored).
constexpr std::array<double, kNumJoints> kLyingJoints = {0.0, 1.6,  -2.8, 0.0, 1.6,  -2.8,
                                                         0.0, -1.6, 2.8,  0.0, -1.6, 2.8};

Eigen::Vector3d rotate(const Eigen::Vector4d& quat, const Eigen::Vector3d& v) {
  mjtNum out[3];
  mju_rotVecQuat(out, v.data(), quat.data());
  return {out[0], out[1], out[2]};
}

}  // namespace

std::array<double, kNumJoints> nominal_joint_positions() {
  return {0.0, 0.4, -0.8, 0.0, 0.4, -0.8, 0.0, -0.4, 0.8, 0.0, -0.4, 0.8};
}

SimConfig sim_config_from(const legd::config::Config& config) {
  SimConfig c;
  c.model.urdf = config.robot.urdf;
  c.model.joint_order = config.robot.joint_order;
  if (config.drives.limits.size() == kNumJoints) {
    for (std::size_t j = 0; j < kNumJoints; ++j)
      c.drives[j].torque_limit = config.drives.limits[j].torque;
  }
  return c;
}

SimRobot::SimRobot(const SimConfig& config)
    : config_(config),
      model_(nullptr),
      drives_(make_drives(config, config.model.timestep, std::make_index_sequence<kNumJoints>{})),
      rng_(config.seed) {
  BuiltModel built = build_model(config.model);
  model_ = std::move(built.model);
  index_ = built.index;
  mjModel* m = model_.get();
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const DriveParams& p = config.drives[j];
    if (p.joint_damping < 0.0 || p.joint_frictionloss < 0.0 || p.armature < 0.0 ||
        p.torque_noise_std < 0.0)
      throw std::invalid_argument("legd::sim: joint friction, armature and noise must be >= 0");
    const int dof = index_.dof_adr[j];
    m->dof_damping[dof] = p.joint_damping;
    m->dof_frictionloss[dof] = p.joint_frictionloss;
    m->dof_armature[dof] = p.armature;
  }
  data_.reset(mj_makeData(m));
  if (!data_.get()) throw std::runtime_error("legd::sim: mj_makeData failed");
  for (int b = 1; b < m->nbody; ++b) nominal_mass_ += m->body_mass[b];
  model_error_ = apply_model_error(m, data_.get(), config.model_error);
  jacp_.assign(3 * static_cast<std::size_t>(m->nv), 0.0);

  const GroundParams& g = config.model.ground;
  const Eigen::Vector3d axis = g.slope_axis.normalized();
  quat_ground_ << std::cos(0.5 * g.slope), std::sin(0.5 * g.slope) * axis;

  // Heights above the ground: put the base at the origin, level, and look at the feet.
  auto lowest_foot_point = [&](const std::array<double, kNumJoints>& q) {
    mj_resetData(m, data_.get());
    for (std::size_t j = 0; j < kNumJoints; ++j) data_->qpos[index_.qpos_adr[j]] = q[j];
    mj_kinematics(m, data_.get());
    double lowest = 0.0;
    for (int geom : index_.foot_geom)
      lowest = std::min(lowest, data_->geom_xpos[3 * geom + 2] - m->geom_size[3 * geom]);
    return lowest;
  };
  standing_height_ = -lowest_foot_point(nominal_joint_positions());
  const ContactParams& cp = config.model.contact;
  lying_height_ = cp.base_box_half_size.z() - cp.base_box_center.z();
  if (cp.base_collision && lowest_foot_point(kLyingJoints) < -lying_height_) {
    throw std::invalid_argument("legd::sim: the base box is too thin for the lying pose");
  }
  reset(standing_state());
}

SimRobot::~SimRobot() = default;

double SimRobot::time() const { return static_cast<double>(steps_) * model_->opt.timestep; }
double SimRobot::timestep() const { return model_->opt.timestep; }

InitialState SimRobot::aligned_state(const std::array<double, kNumJoints>& q,
                                     double height) const {
  InitialState s;
  s.quat_WB = quat_ground_;
  s.p_WB = rotate(quat_ground_, Eigen::Vector3d(0.0, 0.0, height));
  s.q = q;
  return s;
}

InitialState SimRobot::standing_state() const {
  return aligned_state(nominal_joint_positions(), standing_height_);
}

InitialState SimRobot::lying_state() const { return aligned_state(kLyingJoints, lying_height_); }

void SimRobot::reset(const InitialState& state) {
  auto finite = [](const auto& v) { return v.allFinite(); };
  bool ok = finite(state.p_WB) && finite(state.quat_WB) && finite(state.v_WB) &&
            finite(state.omega_B) && state.quat_WB.norm() > 0.5;
  for (std::size_t j = 0; j < kNumJoints; ++j)
    ok = ok && std::isfinite(state.q[j]) && std::isfinite(state.dq[j]);
  if (!ok) throw std::invalid_argument("legd::sim: reset to a non-finite state");

  const mjModel* m = model_.get();
  mj_resetData(m, data_.get());
  const Eigen::Vector4d quat = state.quat_WB.normalized();
  for (int k = 0; k < 3; ++k) {
    data_->qpos[k] = state.p_WB[k];
    data_->qvel[k] = state.v_WB[k];
    data_->qvel[3 + k] = state.omega_B[k];
  }
  for (int k = 0; k < 4; ++k) data_->qpos[3 + k] = quat[k];
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    data_->qpos[index_.qpos_adr[j]] = state.q[j];
    data_->qvel[index_.dof_adr[j]] = state.dq[j];
    drives_[j].reset();
  }
  rng_.reseed(config_.seed);
  gyro_bias_ = config_.sensors.imu.gyro_bias;
  accel_bias_ = config_.sensors.imu.accel_bias;
  steps_ = 0;
  target_time_ = 0.0;
  last_sample_time_ = 0.0;
  clear_base_wrench();
  mj_forward(m, data_.get());
  sample();
}

void SimRobot::set_commands(const std::array<JointCommand, kNumJoints>& commands) {
  for (std::size_t j = 0; j < kNumJoints; ++j) set_command(j, commands[j]);
}

void SimRobot::set_command(std::size_t joint, const JointCommand& command) {
  if (joint >= kNumJoints) return;
  drives_[joint].set_command(command, data_->qpos[index_.qpos_adr[joint]]);
}

void SimRobot::set_base_wrench(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W,
                               double duration) {
  for (int k = 0; k < 3; ++k) {
    wrench_[k] = force_W[k];
    wrench_[3 + k] = torque_W[k];
  }
  wrench_active_ = true;
  const double steps = duration / model_->opt.timestep;
  wrench_end_step_ = (std::isfinite(steps) && steps < 4e18)
                         ? steps_ + static_cast<std::int64_t>(std::llround(steps))
                         : std::numeric_limits<std::int64_t>::max();
}

void SimRobot::clear_base_wrench() {
  wrench_active_ = false;
  wrench_ = {};
  mju_zero(data_->xfrc_applied + 6 * index_.base_body, 6);
}

void SimRobot::set_payload(double mass, const Eigen::Vector3d& p_B, const Eigen::Vector3d& inertia) {
  if (!(mass >= 0.0) || !std::isfinite(mass) || !(inertia.minCoeff() >= 0.0) ||
      !inertia.allFinite() || !p_B.allFinite())
    throw std::invalid_argument("legd::sim: payload mass and inertia must be >= 0");
  mjModel* m = model_.get();
  const int b = index_.payload_body;
  for (int k = 0; k < 3; ++k) {
    m->body_pos[3 * b + k] = p_B[k];
    m->body_ipos[3 * b + k] = 0.0;
    m->body_inertia[3 * b + k] = inertia[k];
  }
  m->body_quat[4 * b] = 1.0;
  m->body_iquat[4 * b] = 1.0;
  for (int k = 1; k < 4; ++k) m->body_quat[4 * b + k] = m->body_iquat[4 * b + k] = 0.0;
  m->body_mass[b] = mass;
  // Subtree masses (MuJoCo derives them at compile time): parents precede children.
  for (int i = 0; i < m->nbody; ++i) m->body_subtreemass[i] = m->body_mass[i];
  for (int i = m->nbody - 1; i > 0; --i)
    m->body_subtreemass[m->body_parentid[i]] += m->body_subtreemass[i];
  mj_forward(m, data_.get());
  sample();
}

std::array<double, kNumJoints> SimRobot::stance_feedforward() const {
  const mjModel* m = model_.get();
  // At rest: qfrc_applied = qfrc_bias - sum_f J_f^T F_f, F_f = (0, 0, m g / 4) in W.
  // qfrc_bias is gravity alone when the velocities are zero; mj_rne recomputes it for the
  // current pose with zero velocity in a copy of the data.
  mjData* d = mj_copyData(nullptr, m, data_.get());
  mju_zero(d->qvel, m->nv);
  mj_forward(m, d);
  double mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  const double share = mass * -m->opt.gravity[2] / static_cast<double>(kNumFeet);
  std::vector<mjtNum> jacp(3 * static_cast<std::size_t>(m->nv));
  std::vector<mjtNum> tau(d->qfrc_bias, d->qfrc_bias + m->nv);
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    const int g = index_.foot_geom[f];
    mjtNum point[3] = {d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1],
                       d->geom_xpos[3 * g + 2] - m->geom_size[3 * g]};
    mj_jac(m, d, jacp.data(), nullptr, point, index_.foot_body[f]);
    for (int v = 0; v < m->nv; ++v) tau[v] -= jacp[2 * m->nv + v] * share;  // z row
  }
  mj_deleteData(d);
  std::array<double, kNumJoints> out{};
  for (std::size_t j = 0; j < kNumJoints; ++j) out[j] = tau[index_.dof_adr[j]];
  return out;
}

void SimRobot::physics_step() {
  const mjModel* m = model_.get();
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    const double q = data_->qpos[index_.qpos_adr[j]];
    const double dq = data_->qvel[index_.dof_adr[j]];
    data_->qfrc_applied[index_.dof_adr[j]] = drives_[j].step(q, dq);
  }
  if (wrench_active_ && steps_ >= wrench_end_step_) clear_base_wrench();
  if (wrench_active_) mju_copy(data_->xfrc_applied + 6 * index_.base_body, wrench_.data(), 6);
  mj_step(m, data_.get());
  ++steps_;
}

void SimRobot::step(double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) return;
  target_time_ += duration;
  const double dt = model_->opt.timestep;
  // Steps until the simulated time is within half a step of the target.
  const auto target_steps = static_cast<std::int64_t>(std::floor(target_time_ / dt + 0.5));
  while (steps_ < target_steps) physics_step();
  // One forward pass so that sensors, contacts and kinematics describe the state now.
  mj_forward(model_.get(), data_.get());
  sample();
}

Eigen::Vector3d SimRobot::slip_velocity(const mjContact& con, int body) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  // Velocity of the body's material point at the contact position (the ground is still),
  // less its component along the contact normal (the frame's first row).
  mj_jac(m, d, jacp_.data(), nullptr, con.pos, body);
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < m->nv; ++k) v[r] += jacp_[static_cast<std::size_t>(r * m->nv + k)] * d->qvel[k];
  const Eigen::Vector3d n(con.frame[0], con.frame[1], con.frame[2]);
  return v - v.dot(n) * n;
}

void SimRobot::sample() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  const double now = time();

  // Ground truth.
  Truth& t = truth_;
  t.time = now;
  for (int k = 0; k < 3; ++k) {
    t.p_WB[k] = d->qpos[k];
    t.v_WB[k] = d->qvel[k];
    t.omega_B[k] = d->qvel[3 + k];
  }
  for (int k = 0; k < 4; ++k) t.quat_WB[k] = d->qpos[3 + k];
  {
    const mjtNum conj[4] = {t.quat_WB[0], -t.quat_WB[1], -t.quat_WB[2], -t.quat_WB[3]};
    mjtNum v_B[3];
    mju_rotVecQuat(v_B, t.v_WB.data(), conj);
    t.v_B = Eigen::Vector3d(v_B[0], v_B[1], v_B[2]);
  }
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    t.q[j] = d->qpos[index_.qpos_adr[j]];
    t.dq[j] = d->qvel[index_.dof_adr[j]];
    t.tau[j] = drives_[j].torque();
  }
  for (std::size_t f = 0; f < kNumFeet; ++f) {
    const int body = index_.foot_body[f];
    t.p_WF[f] = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
    t.f_WF[f].setZero();
    t.foot_contact[f] = false;
    t.foot_slip_velocity[f].setZero();
  }
  t.f_W_base.setZero();
  t.base_contact = false;
  t.f_W_legs.setZero();
  t.leg_contact = false;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    mjtNum local[6];
    mj_contactForce(m, d, c, local);
    // Contact frame rows: normal (from geom1 to geom2), then the two tangents. The force
    // acts on geom2 along +frame, on geom1 along -frame.
    Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) f_W[k] += local[r] * con.frame[3 * r + k];
    for (int side = 0; side < 2; ++side) {
      const int geom = side == 0 ? con.geom1 : con.geom2;
      const Eigen::Vector3d f_on = side == 0 ? Eigen::Vector3d(-f_W) : f_W;
      for (std::size_t f = 0; f < kNumFeet; ++f) {
        if (geom == index_.foot_geom[f]) {
          t.f_WF[f] += f_on;
          t.foot_contact[f] = true;
          t.foot_slip_velocity[f] = slip_velocity(con, index_.foot_body[f]);
        }
      }
      if (geom == index_.base_geom) {
        t.f_W_base += f_on;
        t.base_contact = true;
      }
      for (std::size_t leg = 0; leg < kNumFeet; ++leg) {
        if (geom >= 0 && (geom == index_.thigh_geom[leg] || geom == index_.shank_geom[leg])) {
          t.f_W_legs += f_on;
          t.leg_contact = true;
        }
      }
    }
  }
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    for (int k = 0; k < 3; ++k) moment[k] += m->body_mass[b] * d->xipos[3 * b + k];
  }
  t.mass = mass;
  t.p_W_com = mass > 0.0 ? Eigen::Vector3d(moment / mass) : Eigen::Vector3d::Zero();

  // Sensor readings.
  const SensorParams& sp = config_.sensors;
  const double elapsed = std::max(0.0, now - last_sample_time_);
  last_sample_time_ = now;
  Sensors& s = sensors_;
  s.time = now;
  const double res = sp.encoder.position_resolution;
  for (std::size_t j = 0; j < kNumJoints; ++j) {
    double q = t.q[j] + rng_.gaussian(sp.encoder.position_std);
    if (res > 0.0) q = res * std::round(q / res);
    s.q[j] = q;
    s.dq[j] = t.dq[j] + rng_.gaussian(sp.encoder.velocity_std);
    s.tau[j] = t.tau[j] + rng_.gaussian(config_.drives[j].torque_noise_std);
  }
  const ImuNoise& imu = sp.imu;
  const double walk = std::sqrt(elapsed);
  for (int k = 0; k < 3; ++k) {
    gyro_bias_[k] += rng_.gaussian(imu.gyro_bias_walk * walk);
    accel_bias_[k] += rng_.gaussian(imu.accel_bias_walk * walk);
  }
  for (int k = 0; k < 3; ++k) {
    s.omega_I[k] = d->sensordata[index_.gyro_adr + k] + gyro_bias_[k] + rng_.gaussian(imu.gyro_std);
    s.accel_I[k] = d->sensordata[index_.acc_adr + k] + accel_bias_[k] + rng_.gaussian(imu.accel_std);
  }
  mjtNum quat[4];
  for (int k = 0; k < 4; ++k) quat[k] = d->sensordata[index_.quat_adr + k];
  if (imu.orientation_std > 0.0) {
    // Right-multiply a small rotation exp(delta) expressed in the IMU frame.
    mjtNum delta[3] = {rng_.gaussian(imu.orientation_std), rng_.gaussian(imu.orientation_std),
                       rng_.gaussian(imu.orientation_std)};
    mjtNum qd[4];
    const double angle = mju_norm3(delta);
    if (angle > 0.0) {
      mjtNum axis[3] = {delta[0] / angle, delta[1] / angle, delta[2] / angle};
      mju_axisAngle2Quat(qd, axis, angle);
      mjtNum out[4];
      mju_mulQuat(out, quat, qd);
      mju_copy4(quat, out);
    }
  }
  s.quat_WI = Eigen::Vector4d(quat[0], quat[1], quat[2], quat[3]);
}

}  // namespace legd::sim
