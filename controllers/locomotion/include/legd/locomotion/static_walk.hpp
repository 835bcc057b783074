#pragma once
// StaticWalk: the closed-loop static walk (crawl) and stand that the whole-body controllers
// follow. docs/controller.md ("Static walk") has the design and the measurements behind it.
//
// Cycle: four slots of T/4, one per leg in `order` (default LH, LF, RH, RF). A slot is a
// four-feet phase (fraction `four_feet_fraction`) followed by the swing of its leg. The
// period T shrinks with the commanded speed so that a foot's travel per cycle stays at
// most `stride` (T in [min_period, period]).
//
// COM: the centre of mass follows ZMP preview control (preview.hpp) of a ZMP reference
// that lies, during each swing, at the point of the support triangle inset by
// `zmp_margin` closest to the four feet's centroid, and moves linearly between those
// points in the four-feet phases. The reference is built over the preview horizon from
// the current and the predicted slots (footholds for the current command), so the COM
// starts moving before it has to and its acceleration is consistent with the ZMP staying
// in the support polygon (the QP's contact forces can then produce it).
//
// Closed loop (every decision from the measured state when the measurement is valid):
// - lift-off only when the measured COM has `min_margin` in the measured support triangle
//   and its capture point c + c'/omega (omega = sqrt(g/h)) `capture_margin`; otherwise the
//   four-feet phase is held (phase kHold) and the plan waits, its ZMP reference on the
//   triangle;
// - footholds: c_ref(t_m) + R(yaw(t_m)) r_i about the reference centroid (the integral of
//   the commanded velocity, kept within `max_lead` of the feet) at the middle t_m of the
//   foot's coming stance, plus the capture-point error (measured minus planned) times
//   `capture_gain` (a push is stepped into), within `max_correction`; re-targeted during
//   the first `retarget_until` of a swing;
// - a swing foot that meets the ground (measured contact) after `touchdown_after` of its
//   swing ends the swing there; one that has not by its end reaches down, `reach_depth`
//   at `reach_speed`; a swing whose support the robot is leaving (measured capture point
//   `emergency_margin` nearer the triangle's edge, or further outside it, than the plan's)
//   lands at once;
// - a stance foot that loses contact for `contact_loss_ticks` is re-placed (it reaches
//   down where it is), any swing lands, and no leg lifts until all four are down;
// - the torso height target follows the measured stance feet.
//
// Stop and go: a stop request keeps a leg that has not lifted down and lets a swing land;
// the ZMP reference then moves to the four feet's centroid. A resume starts the next slot
// of the order. The COM target is the preview's state: continuous (C2) at every change.
// A walk that starts from a stance far from the nominal one (after activation) first
// steps in place onto it for one cycle (square-up).
//
// The command is clamped to the declared envelope (vx_forward, vx_backward, vy, yaw_rate
// with the normalised-L2 rule of docs/plugin-api.md); envelope_scale() says by how much.
//
// configure (the constructor) allocates; reset and update are real-time safe.

#include <array>
#include <cstdint>

#include "legd/controller/envelope.hpp"
#include "legd/locomotion/preview.hpp"
#include "legd/locomotion/trajectory.hpp"
#include "legd/locomotion/types.hpp"

namespace legd::locomotion {

struct WalkSettings {
  // ---- timing ----
  double period = 2.8;              ///< [s] longest cycle (slow walking)
  double min_period = 1.6;          ///< [s] shortest cycle
  double stride = 0.24;             ///< [m] largest foot travel per cycle, forward and backward
  double stride_lateral = 0.13;     ///< [m] ... sideways (an ellipse with stride)
  double four_feet_fraction = 0.5;  ///< of a slot, all four feet down
  double step_height = 0.08;        ///< [m] swing apex above the line lift-off -> foothold
  // ---- balance ----
  double zmp_margin = 0.06;      ///< [m] ZMP reference inset in each support triangle
  double zmp_lead = 0.25;        ///< of the four-feet phase: the ZMP reference arrives this early
  double zmp_delay = 0.0;        ///< of the four-feet phase: the ZMP reference leaves this late
  bool zmp_about_reference = true;  ///< ZMP points nearest the reference centroid (else the feet's)
  int zmp_smoothing = 3;         ///< passes moving each ZMP point toward its neighbours
  double lift_zmp_margin = 0.015; ///< [m] the plan's ZMP to the triangle edge before a lift-off
  double min_margin = 0.02;      ///< [m] measured COM to triangle edge before a lift-off
  double capture_margin = 0.0;   ///< [m] measured capture point to triangle edge before a lift-off
  double plan_tolerance = 0.02;  ///< [m] where the plan's own margins are smaller, it may lag them by this
  double emergency_margin = 0.025;  ///< [m] measured capture point's margin in a swing's triangle this far below the plan's: land
  double hold_dwell = 0.3;       ///< [s] while holding, the plan expects the lift-off this far ahead
  double max_sag = 0.07;         ///< [m] no lift-off while the measured base is this far below its height target
  double plan_follow = 0.08;     ///< [m] the COM plan is kept within this of the measured COM
  double com_height = 0.44;      ///< [m] COM above the feet for the preview model (base at torso_height)
  double start_time = 0.6;       ///< [s] least four-feet phase when a walk starts from standing
  PreviewSettings preview;
  // ---- footholds ----
  double capture_gain = 1.0;     ///< foothold shift per metre of capture-point error (beyond the deadband)
  double capture_deadband = 0.02;  ///< [m] capture-point errors below this move no foothold
  double max_correction = 0.12;  ///< [m] largest foothold shift
  double retarget_until = 0.7;   ///< of a swing: the foothold is fixed after this
  double max_lead = 0.1;         ///< [m] reference centroid to the feet's centroid
  // ---- contact ----
  double touchdown_after = 0.5;  ///< of a swing: measured contact from here ends it
  double reach_depth = 0.06;     ///< [m] how far below the foothold a late swing reaches
  double touchdown_depth = 0.02; ///< [m] with contact sensing, swings aim this far below the expected ground
  double reach_speed = 0.2;      ///< [m/s]
  double land_time = 0.12;       ///< [s] an early (emergency) landing
  double touchdown_margin = 0.05;  ///< [s] a late swing: the plan expects the foot down this long after its trajectory ends
  int contact_loss_ticks = 400;   ///< a stance foot without contact this many ticks ...
  double loss_distance = 0.03;   ///< [m] ... and this far from its foothold is lost
  double touchdown_height = 0.03;  ///< [m] a measured contact counts within this of the expected ground
  /// [m] A descending swing foot held up this far above its target (and no longer moving
  /// down) has met the ground: a touch-down, also before a force-threshold detector
  /// reports the contact (it does once the foot carries weight).
  double blocked_gap = 0.01;
  double touchdown_speed = 0.15;  ///< [m/s] a touch-down counts once the foot moves slower than this
  /// [m] A swing ends with a vertical descent from this high above the expected ground
  /// (down to its aim, touchdown_depth below it) at approach_speed: the horizontal motion
  /// is done by then, so the foot lands without sliding. 0: none.
  double approach_height = 0.0;
  double approach_speed = 0.0;   ///< [m/s] (0: no approach)
  double unload_time = 0.1;      ///< [s] a foot is unloaded over this before its lift-off (at most the four-feet phase)
  double load_time = 0.05;       ///< [s] and loaded over this after its touch-down
  // ---- geometry ----
  double torso_height = 0.45;  ///< [m] base origin above the mean stance-foot height
  std::array<double, 2> foot_offset{0.40, 0.246};  ///< [m] |x|, |y| of nominal feet, heading frame
  std::array<int, 4> order{2, 0, 3, 1};           ///< LH, LF, RH, RF (foot indices)
  double square_up_threshold = 0.03;  ///< [m] start-stance deviation that steps in place first
  // ---- envelope (docs/plugin-api.md) ----
  double vx_forward = 0.15;   ///< [m/s]
  double vx_backward = 0.10;  ///< [m/s] magnitude
  double vy = 0.08;           ///< [m/s]
  double yaw_rate = 0.2;      ///< [rad/s]
};

struct GaitCommand {
  bool walk = false;
  double v_x = 0.0, v_y = 0.0;  ///< [m/s] heading frame
  double yaw_rate = 0.0;        ///< [rad/s]
  double height_offset = 0.0;   ///< [m]
};

/// What the walk reads of the robot each tick. Without valid measurements (tests, or a
/// host without an estimate) the walk runs open loop on its plan.
struct GaitMeasurement {
  std::array<Vec3, kFeet> feet{};    ///< [m] contact points, world (from the kinematics)
  std::array<Vec3, kFeet> feet_vel{};  ///< [m/s] their velocities, world
  bool feet_valid = false;
  std::array<bool, kFeet> contact{};  ///< measured contact
  bool contact_valid = false;
  Vec3 com = Vec3::Zero();      ///< [m] centre of mass, world
  double base_z = 0.0;          ///< [m] base origin height, world (valid with com_valid)
  Vec3 com_vel = Vec3::Zero();  ///< [m/s]
  bool com_valid = false;
};

enum class GaitPhase : std::int32_t { kStand = 0, kShift = 1, kSwing = 2, kHold = 3 };

/// Leg states (GaitTargets::leg).
enum class LegState : std::int32_t { kStance = 0, kSwing = 1, kLanding = 2, kReach = 3, kReplace = 4 };

struct GaitTargets {
  StanceMask stance = kAllStance;  ///< feet the controller treats as stance (in contact)
  GaitPhase phase = GaitPhase::kStand;
  int swing_leg = -1;              ///< the slot's leg while it is off the ground
  std::array<LegState, kFeet> leg{};
  Vec3 com = Vec3::Zero(), com_vel = Vec3::Zero(), com_acc = Vec3::Zero();  ///< xy; z = base height target
  double yaw = 0.0, yaw_rate = 0.0;
  std::array<Vec3, kFeet> foot{}, foot_vel{}, foot_acc{};  ///< targets of the feet (stance: foothold)
  Vec3 zmp = Vec3::Zero();  ///< planned ZMP (xy)
  Vec3 zmp_ref = Vec3::Zero();  ///< the preview's ZMP reference at this tick (xy)
  double margin = 0.0;      ///< [m] planned ZMP to the edge of the planned support polygon
  double period = 0.0;      ///< [s] cycle in force
  /// Load factor of each foot for the controller (1 fully loaded): a foot about to lift is
  /// unloaded over the end of the four-feet phase, one that just landed loaded again.
  std::array<double, kFeet> load{1.0, 1.0, 1.0, 1.0};
};

/// Counters of the closed-loop decisions since construction (telemetry, tests).
struct GaitCounters {
  std::uint64_t swings = 0, holds = 0, early_touchdowns = 0, reaches = 0, emergency_landings = 0,
                contact_losses = 0, square_ups = 0, clamped_commands = 0, sag_holds = 0;
};

class StaticWalk {
 public:
  /// Throws std::invalid_argument for inconsistent settings. Not real-time safe.
  explicit StaticWalk(const WalkSettings& settings = {});

  const WalkSettings& settings() const noexcept { return s_; }
  /// Settings that may change between updates (step height, period, torso height, margins,
  /// gains); the preview gains keep the COM height they were made for. Real-time safe.
  WalkSettings& mutable_settings() noexcept { return s_; }

  /// Starts standing on `feet` (world) with the COM at `com` (xy; z = base height) and
  /// heading `yaw`, at time t [s]. Real-time safe.
  void reset(double t, const std::array<Vec3, kFeet>& feet, const Vec3& com, double yaw) noexcept;

  /// Advances to time t [s]. Real-time safe.
  const GaitTargets& update(double t, const GaitCommand& cmd, const GaitMeasurement& m) noexcept;

  const GaitTargets& targets() const noexcept { return out_; }
  const GaitCounters& counters() const noexcept { return counters_; }
  /// Footholds of the stance feet (world); a swinging foot's lift-off point.
  const std::array<Vec3, kFeet>& footholds() const noexcept { return feet_; }
  const SwingTrajectory& swing(int leg) const noexcept { return swing_[static_cast<std::size_t>(leg)]; }
  /// The command after the envelope clamp, and the factor applied (1: inside).
  const GaitCommand& command() const noexcept { return cmd_; }
  double envelope_scale() const noexcept { return scale_; }
  /// The declared envelope (the settings' vx_forward, vx_backward, vy, yaw_rate).
  controller::Envelope envelope() const noexcept { return {s_.vx_forward, s_.vx_backward, s_.vy, s_.yaw_rate}; }
  /// Cycle period [s] for a command (heading frame).
  double period_for(const GaitCommand& cmd) const noexcept;
  /// [m] Deviation of the stance from the nominal one at the last walk start (0: resume).
  double start_deviation() const noexcept { return start_deviation_; }
  int square_up_slots() const noexcept { return square_up_; }

 private:
  struct Slot {
    int leg = 0;
    double start = 0.0, lift = 0.0, touch = 0.0;  // [s]
  };
  struct Ramp {  // ZMP reference, linear from a at t0 to b at t1 (xy)
    double t0 = 0.0, t1 = 0.0;
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  };
  struct Swing {  // a planned swing: its times, support (feet before it), ZMP point
    int leg = 0;
    double start = 0.0, lift = 0.0, touch = 0.0;
    std::array<Vec3, kFeet> feet{};
    Eigen::Vector2d z = Eigen::Vector2d::Zero();
    bool fixed = false;
  };
  static constexpr int kMaxRamps = 40;
  static constexpr int kMaxSwings = 16;

  GaitCommand clamp(const GaitCommand& in) noexcept;
  double slot_time(double period) const noexcept { return period / 4.0; }
  Vec3 nominal(int leg) const noexcept;
  /// Reference centroid dt seconds ahead, and the heading then, for the current command.
  Vec3 c_ref_ahead(double dt) const noexcept;
  /// Foothold of `leg` for a stance whose middle is dt seconds ahead.
  Vec3 foothold(int leg, double dt) const noexcept;
  /// ZMP reference point of a swing of `leg` on the feet `feet`, the swing's middle dt ahead.
  Eigen::Vector2d zmp_point(const std::array<Vec3, kFeet>& feet, int leg, double dt) const noexcept;
  void start_slot(double t, int leg, double four_feet) noexcept;
  void lift_off(double t, const GaitMeasurement& m) noexcept;
  void touch_down(double t, int leg, const GaitMeasurement& m) noexcept;
  void enter_stand(double t) noexcept;
  /// The ZMP reference at time t (from the ramps of the last build).
  Eigen::Vector2d reference_at(double t) const noexcept;
  /// The ZMP reference over the preview horizon from time t0 (every preview step).
  void build_reference(double t0) noexcept;
  void advance_plan(double t) noexcept;
  double stance_deviation() const noexcept;
  bool all_down() const noexcept;
  /// Foot f is the slot's leg before its lift-off and not held loaded: its unloading ramp
  /// applies (the load factor, and the lost-contact check that leaves a light foot alone).
  bool may_unload(int f) const noexcept { return walking_ && !lifted_ && !hold_loaded_ && f == slot_.leg; }

  WalkSettings s_;
  ZmpPreview preview_;
  std::array<Eigen::Vector2d, 1024> ref_{};  // preview reference samples (N <= 1024)
  std::array<Ramp, kMaxRamps> ramps_{};
  std::array<Swing, kMaxSwings> swings_{};
  int nramps_ = 0;

  // plan
  ComState x_ = ComState::Zero();
  Eigen::Vector2d u_ = Eigen::Vector2d::Zero();
  double plan_t_ = 0.0;
  double omega_ = 4.57;  // [1/s] sqrt(g / h)

  // schedule
  bool walking_ = false;
  bool hold_ = false;
  bool hold_loaded_ = false;  ///< holding with the criteria failing: the slot's leg stays loaded
  bool lifted_ = false;  // the current slot's leg has lifted
  int slot_index_ = 0;  // index into order of the current slot
  Slot slot_;
  double period_ = 2.8;
  Eigen::Vector2d zmp_from_ = Eigen::Vector2d::Zero(), zmp_to_ = Eigen::Vector2d::Zero();
  double zmp_from_t_ = 0.0;

  // legs
  std::array<Vec3, kFeet> feet_{};  // stance footholds (world)
  std::array<LegState, kFeet> leg_{};
  std::array<SwingTrajectory, kFeet> swing_{};
  std::array<double, kFeet> swing_t0_{};  // [s] lift-off (or re-place) time
  std::array<double, kFeet> touch_t_{};   // [s] last touch-down
  std::array<int, kFeet> no_contact_{};   // ticks without contact in stance
  std::array<int, kFeet> contact_run_{};  // ticks of contact while off the ground
  Vec3 foothold_nominal_ = Vec3::Zero();  // the swing's foothold before corrections

  // references
  Vec3 c_ref_ = Vec3::Zero();
  double yaw_ = 0.0;
  double last_t_ = 0.0;
  double z_target_ = 0.0;
  GaitCommand cmd_;
  double scale_ = 1.0;
  int stepped_ = 0;
  int square_up_ = 0;
  double start_deviation_ = 0.0;
  GaitTargets out_;
  GaitCounters counters_;
};

}  // namespace legd::locomotion
