#pragma once
// The estimator as a host runs it in its loop: the daemon (DaemonCore) and legd-scenario
// (`state: estimated`) share this wiring, so a scenario's controller sees what the
// daemon's would (docs/estimator.md, "In a host's loop").
//
//   legd::estimator::HostEstimator est(model, legd::estimator::params_from(values, model));
//   every tick:   in.q, in.dq, in.quat_WI, in.omega_I, in.accel_I = readings;
//                 est.update(in, tau_measured, planned_stance_or_null, tick, period);
//                 est.fill(state.base, state.contact);   // the plugin's input
//
// Per tick: the contact detector on the measured joint torques; stance per foot from the
// controller's plan of the previous tick when there is one (its gait knows which foot
// swings; a lightly loaded stance foot of a three-legged stance is still planted, which
// a force threshold does not see), else the detector's stance probability; the filter
// (re)starts only with at least three feet in stance (the height then comes from feet on
// the ground, not from a body lying on its belly); dt is the time since the last accepted
// input (a run of skipped periods is one prediction).
//
// Construction is not real-time safe (throws std::invalid_argument); update, restart and
// fill are real-time safe (no allocation, no throw).

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "legd/controller/plugin_api.h"
#include "legd/dynamics/model.hpp"
#include "legd/estimator/contact_detector.hpp"
#include "legd/estimator/state_estimator.hpp"
#include "legd/estimator/types.hpp"

namespace legd::estimator {

/// Sets the EstimatorParams field named by a key of legd.yaml's `estimator` section
/// (config/README.md; use_foot_height: value != 0). Returns false for an unknown key.
bool set_param(EstimatorParams& params, std::string_view key, double value);

/// The parameters a host uses: the defaults with `values` (key -> value, e.g.
/// legd::config's EstimatorConfig::values) applied, the IMU mounting from the model's
/// `imu_link` frame, max_dt 0.25 s. Throws std::invalid_argument for an unknown key,
/// an imu_link not fixed to the base, or a value out of range.
EstimatorParams params_from(const std::map<std::string, double>& values, const dynamics::Model& model);

class HostEstimator {
 public:
  HostEstimator(const dynamics::Model& model, const EstimatorParams& params);

  /// What update did.
  enum class Result {
    kUpdated,  ///< the input was fused
    kWaiting,  ///< not started: fewer than three feet in stance
    kRefused,  ///< the estimator refused the input (estimator().counters() says why)
  };

  /// A fresh start at the next update with three feet down (e.g. at a stand-up).
  void restart() noexcept;

  /// `in`: q, dq and the IMU readings (stance and dt are set here). `tau`: [Nm] measured
  /// joint torques. `planned_stance`: the controller's stance of the previous tick
  /// (LEGD_NUM_FEET flags), or nullptr to take the detector's. `tick`: the host's tick
  /// counter, `period` [s] its period.
  Result update(EstimatorInput& in, const Vector12d& tau, const std::uint8_t* planned_stance,
                std::uint64_t tick, double period) noexcept;

  bool started() const noexcept { return started_; }
  const StateEstimator& estimator() const noexcept { return estimator_; }
  const ContactDetector& detector() const noexcept { return detector_; }

  /// The plugin's base state (valid once started and while the estimate is valid) and
  /// measured contacts (from the detector; measured_valid once started). Leaves the
  /// contact schedule fields alone.
  void fill(legd_base_state& base, legd_contact_state& contact) const noexcept;

 private:
  StateEstimator estimator_;
  ContactDetector detector_;
  std::uint64_t last_tick_ = 0;
  bool started_ = false;
};

}  // namespace legd::estimator
