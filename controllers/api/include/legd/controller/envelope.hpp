#pragma once
// The command envelope a controller plugin declares (docs/plugin-api.md, "Envelope"):
// read-only parameters envelope.vx_forward [m/s], envelope.vx_backward [m/s, a
// magnitude], envelope.vy [m/s], envelope.yaw_rate [rad/s]. A command (vx, vy, w) is
// inside iff n = sqrt((vx/Vx)^2 + (vy/Vy)^2 + (w/W)^2) <= 1, with Vx = vx_forward for
// vx >= 0 and vx_backward otherwise; outside, it is scaled by 1/n (direction kept).
// A plugin that declares none has no envelope.
//
// Header only, pure, real-time safe. Used by the daemon (it clamps and reports) and by
// legd-ctl (it clamps before sending, and says so), so both agree by construction.
#include <cmath>
#include <string_view>

namespace legd::controller {

struct Envelope {
  double vx_forward = 0.0;   ///< [m/s] > 0
  double vx_backward = 0.0;  ///< [m/s] > 0, a magnitude
  double vy = 0.0;           ///< [m/s] > 0
  double yaw_rate = 0.0;     ///< [rad/s] > 0
  [[nodiscard]] bool valid() const noexcept {
    return vx_forward > 0.0 && vx_backward > 0.0 && vy > 0.0 && yaw_rate > 0.0 && std::isfinite(vx_forward) &&
           std::isfinite(vx_backward) && std::isfinite(vy) && std::isfinite(yaw_rate);
  }
  /// Sets the field a parameter name ("envelope.vy", with or without a "controller/"
  /// prefix) stands for; false if the name is none of the four.
  bool set(std::string_view name, double value) noexcept {
    if (const auto slash = name.rfind('/'); slash != std::string_view::npos) name.remove_prefix(slash + 1);
    if (name == "envelope.vx_forward") vx_forward = value;
    else if (name == "envelope.vx_backward") vx_backward = value;
    else if (name == "envelope.vy") vy = value;
    else if (name == "envelope.yaw_rate") yaw_rate = value;
    else return false;
    return true;
  }
};

/// n of a finite command (0 for a zero command). Precondition: e.valid().
[[nodiscard]] inline double envelope_norm(const Envelope& e, double vx, double vy, double yaw_rate) noexcept {
  const double x = vx / (vx >= 0.0 ? e.vx_forward : e.vx_backward);
  const double y = vy / e.vy;
  const double w = yaw_rate / e.yaw_rate;
  return std::sqrt(x * x + y * y + w * w);
}

/// Scales (vx, vy, yaw_rate) into the envelope if outside it; returns n (<= 1: unchanged).
inline double clamp_to_envelope(const Envelope& e, double& vx, double& vy, double& yaw_rate) noexcept {
  const double n = envelope_norm(e, vx, vy, yaw_rate);
  if (n > 1.0) {
    vx /= n;
    vy /= n;
    yaw_rate /= n;
  }
  return n;
}

}  // namespace legd::controller
