#pragma once
// legd-scenario: what a run records every tick (Sample), the metric kinds computed from
// it, the pass criteria, and the "why" of a failed run. docs/scenarios.md, "Metric kinds".

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scenario.hpp"

namespace legd::scenario {

/// Why a sample counts as fallen (bits of Sample::fallen).
inline constexpr int kFallBase = 1;               ///< the base box touches the ground
inline constexpr int kFallLegs = 2;               ///< a thigh or shank touches the ground
inline constexpr int kFallHeight = 4;             ///< the base origin is below kFallHeightLimit
inline constexpr double kFallHeightLimit = 0.25;  ///< [m] above the ground plane

/// One tick: the state after the physics step (t) and the controller's output of the
/// update that preceded it.
struct Sample {
  double t = 0.0;                                 ///< [s]
  Eigen::Vector3d p = Eigen::Vector3d::Zero();    ///< [m] true base position, world
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< [m] the same in the ground frame G
  double yaw = 0.0;                               ///< [rad] true heading about the ground normal, unwrapped
  double yaw_cmd = 0.0;                           ///< [rad] integral of the commanded yaw rate while walking
  Eigen::Vector3d v = Eigen::Vector3d::Zero();    ///< [m/s] true base velocity, world
  double omega_z = 0.0;                           ///< [rad/s] true, base frame
  std::array<double, 3> e_p{}, e_o{};             ///< [m], [rad] e = x - x_d (paper eq. 10), world
  std::array<double, 6> fhat{};                   ///< [N, Nm] F_hat, world
  double qp_cost = 0.0;
  int qp_status = 0;
  int update_status = 0;  ///< the plugin's update status (LEGD_STATUS_*; -1 not active yet)
  std::uint32_t qp_iterations = 0;
  std::uint64_t qp_active = 0;                                 ///< status.active_set[0]
  std::int32_t plugin_status = 0;                              ///< status.plugin_status (plugin-defined)
  std::array<std::uint8_t, 4> planned{}, touch{}, measured{};  ///< plan, true, detector
  /// [m/s] true slip velocity of each foot in contact (sim::Truth::foot_slip_velocity), W
  std::array<Eigen::Vector3d, 4> slip{};
  std::array<Eigen::Vector3d, 4> p_foot{};                     ///< [m] true foot frame origins, world
  int walk = 0;
  double cmd_vx = 0.0, cmd_vy = 0.0, cmd_yaw = 0.0;  ///< as sent (after the envelope clamp)
  int compensation = 0;                              ///< as the plugin reports it
  double payload = 0.0;                              ///< [kg]
  Eigen::Vector3d push = Eigen::Vector3d::Zero();    ///< [N] force being applied
  int fallen = 0;                                    ///< kFall* bits
  double unknown_weight = 0.0;                       ///< [N] -(true mass - nominal mass) g: payload + model error
  Eigen::Vector3d p_est = Eigen::Vector3d::Zero();   ///< [m] estimator's base position
  Eigen::Vector3d v_est = Eigen::Vector3d::Zero();   ///< [m/s] estimator's base velocity, W
};

/// What the metrics see besides the samples.
struct RunContext {
  std::optional<double> kp_z;  ///< [N/m] the plugin's torso.kp_z, if it has one
  std::string plugin;          ///< its name, for messages
  double end = 0.0;            ///< [s] the planned end of the run
  double stopped_at = 0.0;     ///< [s] where it really ended (< end: stopped on a fall)
  bool short_run = false;      ///< --short: criteria marked full_only are not judged
};

/// A computed metric.
struct Figure {
  enum class State {
    kOk,
    kNotApplicable,  ///< does not apply to this run (no fall, not reached): criteria skipped
    kUnavailable,    ///< the plugin does not provide what it needs: criteria on it fail
    kError,          ///< the scenario asks for something impossible: the run fails
  };
  State state = State::kOk;
  double value = 0.0;
  std::string unit;
  std::string note;  ///< why n/a or the error
  bool ok() const { return state == State::kOk; }
};

struct NamedFigure {
  std::string name;
  Figure figure;
};

/// Empty if the metric's kind and its of / along / foot fit together, else the problem
/// (for the loader's message).
std::string metric_problem(const Metric& m);

/// The names of the signals a statistic kind takes (`of:`), and of the kinds.
std::span<const std::string_view> signal_names();
std::span<const std::string_view> kind_names();

Figure compute(const Metric& m, std::span<const Sample> samples, const RunContext& ctx);

/// The verdict of the criteria on computed figures: each failed criterion as one line
/// ("speed_ratio = 0.62 ratio < min 0.8 (by 0.18)"). A metric that could not be computed
/// (unavailable, error) fails its criteria; one that does not apply (n/a) is skipped and
/// said so in `notes`.
struct Verdict {
  bool pass = true;
  std::vector<std::string> failures;
  std::vector<std::string> notes;
};
Verdict judge(const Scenario& s, std::span<const NamedFigure> figures, bool short_run = false);

/// The run's story where it went wrong, in time order: the first QP failure, the first
/// planned-stance foot off the ground for 25 ms or more, the peak torso height error in
/// the second before the fall, the fall and its cause. Empty for an uneventful run.
std::string diagnose(std::span<const Sample> samples);

}  // namespace legd::scenario
