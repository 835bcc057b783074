#pragma once
// The one place the HQP plugin (and bench_controllers' walk recorder) uses the gait
// (legd::locomotion's closed-loop static walk, the same walk as impedance_qp): it feeds the
// walk what it measures of a tick (impedance_qp::gait_measurement: feet, COM, the host's
// contacts) and turns its targets into the task targets of impedance_qp::Targets
// (make_targets: base origin placed so that the COM lands on the walk's COM target).
// When the walk's inputs change, only this adapter changes.
//
// Real-time safe (reset, update).

#include "legd/controller/plugin_api.h"
#include "legd/impedance_qp/controller.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace legd::hqp {

class GaitAdapter {
 public:
  explicit GaitAdapter(const locomotion::WalkSettings& settings = {}) : gait_(settings) {}

  locomotion::WalkSettings& settings() noexcept { return gait_.mutable_settings(); }
  const locomotion::WalkSettings& settings() const noexcept { return gait_.settings(); }

  /// Starts standing on the measured feet at time t [s] (terms: set_state of this tick).
  void reset(double t, const impedance_qp::WholeBodyController& terms) noexcept;
  /// This tick's targets for the command (terms: set_state of this tick; contact: the
  /// host's measured contacts, none: the walk detects touch-downs from the kinematics).
  const impedance_qp::Targets& update(double t, const legd_command& command,
                                      const impedance_qp::WholeBodyController& terms,
                                      const legd_contact_state* contact = nullptr) noexcept;

  /// The walk's declared envelope.
  controller::Envelope envelope() const noexcept { return gait_.envelope(); }
  /// The planner's output of the last update (phase, swing leg, margin).
  const locomotion::GaitTargets& gait_targets() const noexcept { return gait_.targets(); }
  const impedance_qp::Targets& targets() const noexcept { return targets_; }

 private:
  locomotion::StaticWalk gait_;
  impedance_qp::Targets targets_;
};

}  // namespace legd::hqp
