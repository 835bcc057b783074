// The series-elastic drive model on its own (no MuJoCo): control law per mode, tracking
// bandwidth, saturation.

#include "legd/sim/drive.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace legd::sim {
namespace {

constexpr double kDt = 0.0005;

JointCommand torque_command(double tau) { return {DriveMode::kTorque, tau, 0.0, 0.0, 0.0, 0.0}; }

// Steady-state amplitude of the output for a unit sine reference at f [Hz].
double sine_gain(const DriveParams& p, double f) {
  SeaDrive drive(p, kDt);
  const double w = 2.0 * std::numbers::pi * f;
  double peak = 0.0;
  const int settle = static_cast<int>(0.2 / kDt);
  const int total = settle + static_cast<int>(0.2 / kDt);
  for (int k = 0; k < total; ++k) {
    drive.set_command(torque_command(std::sin(w * k * kDt)), 0.0);
    const double out = drive.step(0.0, 0.0);
    if (k >= settle) peak = std::max(peak, std::abs(out));
  }
  return peak;
}

TEST(SeaDrive, FirstOrderStepHasTheConfiguredTimeConstant) {
  DriveParams p;
  p.bandwidth_hz = 80.0;
  SeaDrive drive(p, kDt);
  drive.set_command(torque_command(10.0), 0.0);
  const double tau_c = 1.0 / (2.0 * std::numbers::pi * p.bandwidth_hz);  // ~1.99 ms
  // Exact discretisation: after n steps the output is 10 (1 - exp(-n dt / T)).
  for (int n = 1; n <= 40; ++n) {
    const double out = drive.step(0.0, 0.0);
    EXPECT_NEAR(out, 10.0 * (1.0 - std::exp(-n * kDt / tau_c)), 1e-9) << "step " << n;
  }
  // 63.2 % is crossed between 1.5 and 2.5 ms for 80 Hz (T = 1.99 ms).
  SeaDrive again(p, kDt);
  again.set_command(torque_command(1.0), 0.0);
  int n63 = 0;
  while (again.step(0.0, 0.0) < 1.0 - std::exp(-1.0)) ++n63;
  EXPECT_NEAR((n63 + 1) * kDt, tau_c, kDt);
}

TEST(SeaDrive, GainAtTheBandwidthIsMinus3dB) {
  for (int order : {1, 2}) {
    DriveParams p;
    p.order = order;
    p.bandwidth_hz = 80.0;
    p.torque_limit = 100.0;
    // The zero-order hold on the reference adds no gain error worth more than ~1 %.
    EXPECT_NEAR(sine_gain(p, 80.0), 1.0 / std::sqrt(2.0), 0.015) << "order " << order;
    EXPECT_NEAR(sine_gain(p, 5.0), 1.0, 0.01) << "order " << order;
    EXPECT_LT(sine_gain(p, 400.0), order == 1 ? 0.25 : 0.06) << "order " << order;
  }
}

TEST(SeaDrive, ResponseDoesNotDependOnTheStep) {
  DriveParams p;
  p.order = 2;
  SeaDrive fine(p, kDt / 4.0);
  SeaDrive coarse(p, kDt);
  fine.set_command(torque_command(20.0), 0.0);
  coarse.set_command(torque_command(20.0), 0.0);
  for (int k = 0; k < 40; ++k) {
    double f = 0.0;
    for (int s = 0; s < 4; ++s) f = fine.step(0.0, 0.0);
    EXPECT_NEAR(coarse.step(0.0, 0.0), f, 1e-9);
  }
}

TEST(SeaDrive, SaturatesAtTheTorqueLimit) {
  for (int order : {1, 2}) {
    DriveParams p;
    p.order = order;
    p.damping_ratio = 0.3;  // overshoots: the output clamp must hold
    SeaDrive drive(p, kDt);
    drive.set_command(torque_command(-100.0), 0.0);
    double lowest = 0.0;
    for (int k = 0; k < 200; ++k) lowest = std::min(lowest, drive.step(0.0, 0.0));
    EXPECT_DOUBLE_EQ(drive.reference(), -40.0);
    EXPECT_GE(lowest, -40.0);
    EXPECT_NEAR(drive.torque(), -40.0, 1e-6) << "order " << order;
  }
  // An impedance law asking for more than the limit is clamped too.
  DriveParams p;
  SeaDrive drive(p, kDt);
  drive.set_command({DriveMode::kImpedance, 0.0, 1.0, 0.0, 200.0, 0.0}, 0.0);
  drive.step(0.0, 0.0);
  EXPECT_DOUBLE_EQ(drive.reference(), 40.0);
}

TEST(SeaDrive, ControlLawOfEachMode) {
  DriveParams p;
  p.freeze_kp = 50.0;
  p.freeze_kd = 1.5;
  SeaDrive drive(p, kDt);
  EXPECT_DOUBLE_EQ(drive.control_law(0.3, 2.0), 0.0);  // starts off
  drive.set_command({DriveMode::kDamping, 7.0, 1.0, 1.0, 100.0, 2.5}, 0.0);
  EXPECT_DOUBLE_EQ(drive.control_law(0.3, 2.0), -5.0);
  drive.set_command({DriveMode::kTorque, 7.0, 1.0, 1.0, 100.0, 2.5}, 0.0);
  EXPECT_DOUBLE_EQ(drive.control_law(0.3, 2.0), 7.0);
  drive.set_command({DriveMode::kImpedance, 1.0, 0.5, 1.0, 100.0, 2.5}, 0.0);
  EXPECT_DOUBLE_EQ(drive.control_law(0.3, 2.0), 1.0 + 100.0 * 0.2 + 2.5 * (1.0 - 2.0));
  // Freeze holds the position at entry with the freeze gains, whatever the command says.
  drive.set_command({DriveMode::kFreeze, 9.0, 3.0, 3.0, 999.0, 99.0}, 0.25);
  EXPECT_DOUBLE_EQ(drive.frozen_position(), 0.25);
  EXPECT_DOUBLE_EQ(drive.control_law(0.3, 2.0), 50.0 * (0.25 - 0.3) - 1.5 * 2.0);
  drive.set_command({DriveMode::kFreeze, 0.0, 0.0, 0.0, 0.0, 0.0}, 0.9);  // still frozen
  EXPECT_DOUBLE_EQ(drive.frozen_position(), 0.25);
  drive.set_command({DriveMode::kOff, 0.0, 0.0, 0.0, 0.0, 0.0}, 0.0);
  drive.set_command({DriveMode::kFreeze, 0.0, 0.0, 0.0, 0.0, 0.0}, -0.4);  // re-entered
  EXPECT_DOUBLE_EQ(drive.frozen_position(), -0.4);
}

TEST(SeaDrive, OffDecaysToZeroAndNonFiniteCommandsGiveZero) {
  DriveParams p;
  SeaDrive drive(p, kDt);
  drive.set_command(torque_command(30.0), 0.0);
  for (int k = 0; k < 100; ++k) drive.step(0.0, 0.0);
  drive.set_command({}, 0.0);
  for (int k = 0; k < 100; ++k) drive.step(0.0, 0.0);  // 50 ms = 25 time constants
  EXPECT_NEAR(drive.torque(), 0.0, 1e-9);
  drive.set_command(torque_command(std::numeric_limits<double>::quiet_NaN()), 0.0);
  drive.step(0.0, 0.0);
  EXPECT_EQ(drive.reference(), 0.0);
  EXPECT_TRUE(std::isfinite(drive.torque()));
}

TEST(SeaDrive, RejectsBadParameters) {
  DriveParams p;
  EXPECT_THROW(SeaDrive(p, 0.0), std::invalid_argument);
  p.order = 3;
  EXPECT_THROW(SeaDrive(p, kDt), std::invalid_argument);
  p = {};
  p.bandwidth_hz = -1.0;
  EXPECT_THROW(SeaDrive(p, kDt), std::invalid_argument);
  p = {};
  p.torque_limit = 0.0;
  EXPECT_THROW(SeaDrive(p, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace legd::sim
