#include "legd/estimator/host_estimator.hpp"

#include <stdexcept>

namespace legd::estimator {

bool set_param(EstimatorParams& p, std::string_view key, double value) {
  struct Field {
    std::string_view name;
    double EstimatorParams::*field;
  };
  static constexpr Field kFields[] = {
      {"accel_noise_density", &EstimatorParams::accel_noise_density},
      {"base_position_random_walk", &EstimatorParams::base_position_random_walk},
      {"foot_stance_random_walk", &EstimatorParams::foot_stance_random_walk},
      {"foot_swing_random_walk", &EstimatorParams::foot_swing_random_walk},
      {"kinematic_position_std", &EstimatorParams::kinematic_position_std},
      {"kinematic_velocity_std", &EstimatorParams::kinematic_velocity_std},
      {"foot_height_std", &EstimatorParams::foot_height_std},
      {"foot_height_in_stance", &EstimatorParams::foot_height_in_stance},
      {"stance_threshold", &EstimatorParams::stance_threshold},
      {"stance_noise_exponent", &EstimatorParams::stance_noise_exponent},
      {"max_velocity_std", &EstimatorParams::max_velocity_std},
      {"initial_velocity_std", &EstimatorParams::initial_velocity_std},
  };
  if (key == "use_foot_height") {
    p.use_foot_height = value != 0.0;
    return true;
  }
  for (const Field& f : kFields) {
    if (f.name == key) {
      p.*f.field = value;
      return true;
    }
  }
  return false;
}

EstimatorParams params_from(const std::map<std::string, double>& values, const dynamics::Model& model) {
  EstimatorParams p;
  for (const auto& [key, value] : values) {
    if (!set_param(p, key, value)) throw std::invalid_argument("estimator: unknown parameter '" + key + "'");
  }
  // The IMU's mounting is the URDF's imu_link frame on the base.
  const int imu = model.frame_id("imu_link");
  const dynamics::Frame& f = model.frames[static_cast<std::size_t>(imu)];
  if (f.body != 0) throw std::invalid_argument("imu_link must be fixed to the base link");
  p.R_BI = f.R_BF;
  p.p_BI = f.p_BF;
  p.max_dt = 0.25;  // a run of skipped periods is still one prediction, not a rejection
  validate(p);
  return p;
}

HostEstimator::HostEstimator(const dynamics::Model& model, const EstimatorParams& params)
    : estimator_(model, params), detector_(model) {}

void HostEstimator::restart() noexcept {
  estimator_.reset();
  started_ = false;
}

HostEstimator::Result HostEstimator::update(EstimatorInput& in, const Vector12d& tau,
                                            const std::uint8_t* planned_stance, std::uint64_t tick,
                                            double period) noexcept {
  const Eigen::Vector4d quat_WB = estimator_.initialized() ? estimator_.output().quat_WB : in.quat_WI;
  detector_.update(in.q, tau, quat_WB);
  int stance_feet = 0;
  for (std::size_t f = 0; f < kNumLegs; ++f) {
    const double p = planned_stance != nullptr ? (planned_stance[f] != 0 ? 1.0 : 0.0)
                                               : detector_.stance_probability()[f];
    in.stance[f] = p;
    stance_feet += p >= 0.5 ? 1 : 0;
  }
  if (!started_ && stance_feet < 3) return Result::kWaiting;
  in.dt = started_ ? static_cast<double>(tick - last_tick_) * period : period;
  if (!estimator_.update(in)) return Result::kRefused;
  started_ = true;
  last_tick_ = tick;
  return Result::kUpdated;
}

void HostEstimator::fill(legd_base_state& base, legd_contact_state& contact) const noexcept {
  const EstimatorOutput& e = estimator_.output();
  base.valid = (started_ && e.valid) ? 1 : 0;
  for (int i = 0; i < 3; ++i) {
    base.p_WB[i] = e.p_WB[i];
    base.v_WB[i] = e.v_WB[i];
    base.omega_B[i] = e.omega_B[i];
  }
  for (int i = 0; i < 4; ++i) base.q_WB[i] = e.quat_WB[i];
  contact.measured_valid = started_ ? 1 : 0;
  for (std::size_t f = 0; f < LEGD_NUM_FEET; ++f) contact.measured[f] = detector_.contact()[f] ? 1 : 0;
}

}  // namespace legd::estimator
