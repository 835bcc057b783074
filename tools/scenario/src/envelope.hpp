#pragma once
// legd-scenario: the command envelope a plugin declares (read-only parameters
// envelope.vx_forward, envelope.vx_backward, envelope.vy, envelope.yaw_rate; TEAM.md's
// convention, issue 11) and the clamp the daemon applies to a command outside it: scaled
// by 1/n, n = sqrt((vx/Vx)^2 + (vy/Vy)^2 + (w/W)^2), the direction kept. The runner
// clamps as the daemon does and reports each clamp.

#include <optional>

#include "legd/controller/loader.hpp"

namespace legd::scenario {

struct Envelope {
  double vx_forward = 0.0;   ///< [m/s]
  double vx_backward = 0.0;  ///< [m/s] a magnitude
  double vy = 0.0;           ///< [m/s]
  double yaw_rate = 0.0;     ///< [rad/s]
};

/// The plugin's envelope, or nullopt if it declares none of the four parameters. An axis
/// it leaves out is unbounded.
std::optional<Envelope> envelope_of(const controller::ControllerInstance& controller);

struct Command {
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;
};

/// The command inside the envelope; n > 1 when it was scaled.
Command clamp(const Envelope& envelope, const Command& command, double& n);

}  // namespace legd::scenario
