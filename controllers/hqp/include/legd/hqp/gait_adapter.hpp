#pragma once
// The one place the HQP plugin (and bench_controllers' walk recorder) uses the gait
// (legd::locomotion, the lead's planner, the same crawl as impedance_qp): it feeds the
// planner from the measured state of a tick and turns its targets into the task targets
// of impedance_qp::Targets (make_targets: base origin placed so that the COM lands on the
// gait's COM target). When the planner's inputs change, only this adapter changes.
//
// Real-time safe (reset, update).

#include "legd/controller/plugin_api.h"
#include "legd/impedance_qp/controller.hpp"
#include "legd/locomotion/gait.hpp"

namespace legd::hqp {

class GaitAdapter {
 public:
  explicit GaitAdapter(const locomotion::GaitSettings& settings = {}) : gait_(settings) {}

  locomotion::GaitSettings& settings() noexcept { return gait_.settings(); }
  const locomotion::GaitSettings& settings() const noexcept { return gait_.settings(); }

  /// Starts standing on the measured feet at time t [s] (terms: set_state of this tick).
  void reset(double t, const impedance_qp::WholeBodyController& terms) noexcept;
  /// This tick's targets for the command (terms: set_state of this tick).
  const impedance_qp::Targets& update(double t, const legd_command& command,
                                      const impedance_qp::WholeBodyController& terms) noexcept;

  /// The planner's output of the last update (phase, swing leg, margin).
  const locomotion::GaitTargets& gait_targets() const noexcept { return gait_.targets(); }
  const impedance_qp::Targets& targets() const noexcept { return targets_; }

 private:
  locomotion::CrawlGait gait_;
  impedance_qp::Targets targets_;
};

}  // namespace legd::hqp
