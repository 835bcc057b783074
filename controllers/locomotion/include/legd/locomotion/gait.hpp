#pragma once
// Static walking (crawl) and stand: the planner that feeds the impedance tasks.
//
// A gait cycle of `period` seconds has four slots, one per leg in `order` (default LH, LF,
// RH, RF). Each slot starts with a shift phase (all four feet on the ground, fraction
// `shift_fraction` of the slot) in which the centre of mass moves, along a quintic (from
// the COM target's state at that tick to rest; in steady walking rest to rest), to the point of the triangle of the three feet
// that stay down, inset by `shift_margin`, closest to the centroid of the four feet (the
// least travel that leaves the margin); then that leg swings while the COM moves on, inside
// the same inset triangle, toward the next slot's target (swing_com_motion; off: it holds
// still), so the next shift is shorter. The planner reports the margin (distance from the COM target to the nearest
// edge of the support polygon) and refuses to lift a leg whose triangle would leave less
// than `min_margin`: it then holds the stance (plugin status) instead.
//
// Footholds: at lift-off, leg i aims for c + v_W L + R(yaw + yaw_rate L) r_i, with c the
// reference centroid (the feet's centroid at the walk start plus the integral of the
// commanded velocity, kept near the measured centroid; reference_centroid off: the
// measured centroid), r_i the nominal foot position in the heading frame, and the
// look-ahead L = 5/8 period, for which the feet (and so the torso) advance by exactly the
// commanded velocity per cycle (docs/controller.md). The heading yaw integrates the
// commanded yaw rate. Swing feet follow a quintic in the horizontal plane and in height
// plus an apex bump 64 s^3 (1 - s)^3 step_height, so position, velocity and acceleration are
// continuous and velocity is zero at lift-off and touch-down.
//
// Stop and go (walk false, e.g. the daemon's velocity command timed out, then true again).
// What a user of the robot expects: it comes to a four-feet stand within at most half a
// slot, never with a foot in the air, and walks on from wherever it stands, without a jolt.
// So the command is read only where the plan in progress ends at rest: at a lift-off (the
// shift's COM quintic has ended) and at a touch-down (the swing and the COM motion during
// it have ended). A stop request in a shift keeps that slot's leg down (it is not lifted
// with a zero-velocity foothold: such a half step left a hind leg a look-ahead behind the
// walking pattern, stretched, and the QP's torque and friction rows chattered one cycle
// after the resume); a stop request in a swing lets the swing land on its foothold. Then
// the COM target moves (quintic) to the centroid of the four measured feet. A resume
// starts the next slot of the order at once, from the measured stance, the reference
// centroid at its centroid, the held heading. Every COM quintic starts from the previous
// one's position, velocity and acceleration (and ends at rest), so the COM target is
// continuous (C2) across both, also for a resume while the COM is still on its way to the
// stand. A short stop request that is over before the next lift-off or touch-down changes
// nothing.
//
// Start from an odd stance (e.g. after a soft stand-up, feet several cm further out than
// foot_offset). The crawl assumes the stance of steady walking: a leg that is far behind
// when the torso starts to advance falls further behind until its turn, three slots later,
// and a hind leg ends up stretched (in MuJoCo the QP's torque bounds then chatter, as in the
// stop-and-go defect). So at a walk start from a stance this gait has not stepped a whole
// walking cycle onto (after activation), the stance is compared with the nominal one:
// further than square_up_threshold, the gait first steps in place for one cycle, each leg
// onto its nominal foot about the centroid the stance had at the walk start (so the stance
// ends exactly nominal about it), command velocity and yaw rate not applied and the COM
// still while a leg swings (the shifts move it), then walks at the command from that
// square stance. A resume after a stop continues the walking pattern and walks at once.
//
// The clock is the tick count: time = tick * tick_period. Real-time safe (update).

#include "legd/locomotion/types.hpp"

#include <array>
#include <cstdint>

namespace legd::locomotion {

struct GaitSettings {
  double period = 2.8;          ///< [s] one cycle (four swings)
  double shift_fraction = 0.5;  ///< of a slot, spent shifting the COM before the swing
  double step_height = 0.08;    ///< [m] swing apex above the straight line lift-off -> touch-down
  double min_margin = 0.03;     ///< [m] COM to support-triangle edge before a leg may lift
  double shift_margin = 0.04;   ///< [m] margin the COM shift aims for (>= min_margin)
  /// During a swing, move the COM (inside the support triangle) toward the next slot's
  /// target, so the four-feet shift is shorter (lower COM acceleration).
  bool swing_com_motion = true;
  /// Footholds about the reference centroid (integral of the commanded velocity since the
  /// walk started) instead of the measured one: the gait advances at the commanded speed
  /// from the first cycle.
  bool reference_centroid = true;
  /// Catching up with the reference may make a step (along v) at most this fraction
  /// longer than the steady step v period.
  double max_catch_up = 0.25;
  /// [m] A walk that starts from a stance further than this from the nominal one (a foot's
  /// offset from the centroid against its nominal foot), unless the stance is the walking
  /// pattern this gait stepped (a resume), first steps in place for one cycle onto the
  /// nominal stance (square-up), then walks.
  double square_up_threshold = 0.03;
  double max_speed = 0.15;      ///< [m/s] commanded |(v_x, v_y)| is clamped to this
  double max_yaw_rate = 0.5;    ///< [rad/s]
  double torso_height = 0.47;   ///< [m] base origin above the mean stance-foot height
  std::array<double, 2> foot_offset{0.46, 0.246};  ///< [m] |x|, |y| of nominal feet, heading frame
  std::array<int, 4> order{2, 0, 3, 1};           ///< LH, LF, RH, RF (foot indices)
};

/// A quintic swing: p(s) from p0 to p1 for s in [0, 1] plus the apex bump in z.
struct SwingTrajectory {
  Vec3 p0 = Vec3::Zero();
  Vec3 p1 = Vec3::Zero();
  double height = 0.0;
  double duration = 1.0;  ///< [s]
  /// Position, velocity, acceleration at time t since lift-off (clamped to [0, duration]).
  void evaluate(double t, Vec3& p, Vec3& v, Vec3& a) const noexcept;
};

/// Signed distance [m] of point c (xy) to the edges of the convex polygon through the
/// given feet (xy), positive inside. count 3 (any order) or 4 (order LF, RF, LH, RH).
double support_margin(const std::array<Vec3, kFeet>& feet, StanceMask stance, const Vec3& c) noexcept;

struct GaitCommand {
  bool walk = false;
  double v_x = 0.0, v_y = 0.0;  ///< [m/s] heading frame
  double yaw_rate = 0.0;        ///< [rad/s]
  double height_offset = 0.0;   ///< [m]
};

enum class GaitPhase : std::int32_t { kStand = 0, kShift = 1, kSwing = 2, kHold = 3 };

struct GaitTargets {
  StanceMask stance = kAllStance;
  GaitPhase phase = GaitPhase::kStand;
  int swing_leg = -1;
  Vec3 com = Vec3::Zero(), com_vel = Vec3::Zero(), com_acc = Vec3::Zero();  ///< xy; z = base height target
  double yaw = 0.0, yaw_rate = 0.0;
  std::array<Vec3, kFeet> foot{}, foot_vel{}, foot_acc{};  ///< swing feet (stance: foothold)
  double margin = 0.0;  ///< [m] support margin of the COM target this tick
};

class CrawlGait {
 public:
  explicit CrawlGait(const GaitSettings& settings = {}) : s_(settings) {}
  GaitSettings& settings() noexcept { return s_; }
  const GaitSettings& settings() const noexcept { return s_; }

  /// Starts standing on the feet `feet` (world) with the COM target `com` (xy) and heading
  /// `yaw`, at time t [s].
  void reset(double t, const std::array<Vec3, kFeet>& feet, const Vec3& com, double yaw) noexcept;

  /// Advances to time t [s] with the command; feet: measured foot positions (world), used
  /// for the feet that are in stance at a slot boundary. Returns this tick's targets.
  const GaitTargets& update(double t, const GaitCommand& cmd, const std::array<Vec3, kFeet>& feet) noexcept;

  const GaitTargets& targets() const noexcept { return out_; }
  /// Footholds of the feet (the swing leg's lift-off point while it swings).
  const std::array<Vec3, kFeet>& footholds() const noexcept { return feet_; }
  /// The current (or last) swing.
  const SwingTrajectory& swing() const noexcept { return swing_; }
  /// [m] Deviation of the stance from the nominal one at the last walk start (0: a resume).
  double start_deviation() const noexcept { return start_deviation_; }
  /// Slots of stepping in place left (square-up; 0: walking at the command).
  int square_up_slots() const noexcept { return square_up_; }

 private:
  double slot_duration() const noexcept { return s_.period / 4.0; }
  void start_slot(double t, const GaitCommand& cmd) noexcept;
  /// Ends the walk: four feet down on `feet` (measured), the COM target to their centroid.
  void enter_stand(double t, const std::array<Vec3, kFeet>& feet) noexcept;
  Vec3 centroid(StanceMask m) const noexcept;
  static Vec3 centroid_of(const std::array<Vec3, kFeet>& feet) noexcept;
  /// The point of the triangle of all feet but `leg`, inset by shift_margin, closest to p.
  Vec3 inset_target(const std::array<Vec3, kFeet>& feet, int leg, const Vec3& p) const noexcept;
  /// COM xy (position, velocity, acceleration) of the current quintic at time t.
  void evaluate_com(double t, GaitTargets& o) const noexcept;
  /// A new COM quintic from the current one's state at t to `to` (xy) at rest.
  void plan_com(double t, const Vec3& to, double duration) noexcept;
  /// Nominal foot of `leg` in the heading frame [m].
  Vec3 nominal(int leg) const noexcept;
  /// Largest horizontal distance [m] of a foot's offset from the centroid of feet_ from
  /// its nominal foot (heading yaw_).
  double stance_deviation() const noexcept;

  GaitSettings s_;
  std::array<Vec3, kFeet> feet_{};  // footholds of the stance feet (world)
  bool walking_ = false;
  bool hold_ = false;               // refused to lift (margin)
  int slot_ = 0;                    // index into order
  double slot_start_ = 0.0;
  double last_t_ = 0.0;
  double yaw_ = 0.0;
  Vec3 c_ref_ = Vec3::Zero();       // reference centroid (xy), integrates the command
  Vec3 com_from_ = Vec3::Zero(), com_to_ = Vec3::Zero();
  Vec3 com_v0_ = Vec3::Zero(), com_a0_ = Vec3::Zero();  // at com_from_ [m/s], [m/s^2]
  double shift_start_ = 0.0, shift_duration_ = 0.0;
  int stepped_ = 0;                 // swings at the command since reset or a square-up (max 4)
  int square_up_ = 0;               // slots of stepping in place left
  double start_deviation_ = 0.0;
  SwingTrajectory swing_;
  bool swing_planned_ = false;
  GaitTargets out_;
};

}  // namespace legd::locomotion
