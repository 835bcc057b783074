#include "envelope.hpp"

#include <cmath>
#include <limits>

namespace legd::scenario {

std::optional<Envelope> envelope_of(const controller::ControllerInstance& controller) {
  constexpr double kUnbounded = std::numeric_limits<double>::infinity();
  Envelope e{kUnbounded, kUnbounded, kUnbounded, kUnbounded};
  bool any = false;
  auto read = [&](const char* name, double& field) {
    const auto r = controller.get_param(name);
    if (!r.ok()) return;
    field = r.value;
    any = true;
  };
  read("envelope.vx_forward", e.vx_forward);
  read("envelope.vx_backward", e.vx_backward);
  read("envelope.vy", e.vy);
  read("envelope.yaw_rate", e.yaw_rate);
  if (!any) return std::nullopt;
  return e;
}

Command clamp(const Envelope& e, const Command& c, double& n) {
  auto term = [](double v, double limit) {
    if (v == 0.0) return 0.0;
    if (!(limit > 0.0)) return std::numeric_limits<double>::infinity();  // a zero limit: nothing allowed
    return (v / limit) * (v / limit);
  };
  const double vx_limit = c.vx >= 0.0 ? e.vx_forward : e.vx_backward;
  n = std::sqrt(term(c.vx, vx_limit) + term(c.vy, e.vy) + term(c.yaw_rate, e.yaw_rate));
  if (!(n > 1.0)) return c;
  if (!std::isfinite(n)) return {};
  return {c.vx / n, c.vy / n, c.yaw_rate / n};
}

}  // namespace legd::scenario
