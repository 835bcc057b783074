#include "legd/sim/model_error.hpp"

#include <cmath>
#include <stdexcept>

#include "legd/sim/random.hpp"

namespace legd::sim {

std::vector<BodyError> apply_model_error(mjModel* m, mjData* d, const ModelError& e) {
  auto in = [](double v, double hi) { return std::isfinite(v) && v >= 0.0 && v <= hi; };
  if (!in(e.mass, 0.9) || !in(e.com, 0.2) || !in(e.inertia, 0.9))
    throw std::invalid_argument("legd::sim: model_error: mass and inertia in [0, 0.9], com in [0, 0.2] m");
  std::vector<BodyError> out;
  if (!e.any()) return out;
  Rng rng(e.seed);
  auto draw = [&](double half) { return half * (2.0 * rng.uniform() - 1.0); };
  for (int b = 1; b < m->nbody; ++b) {
    if (!(m->body_mass[b] > 0.0)) continue;
    BodyError r;
    r.body = b;
    r.mass_nominal = m->body_mass[b];
    // Always draw all five numbers, so that a body's error does not depend on which
    // ranges are zero.
    const double um = draw(e.mass);
    const double ux = draw(e.com), uy = draw(e.com), uz = draw(e.com);
    const double ui = draw(e.inertia);
    m->body_mass[b] *= 1.0 + um;
    r.mass = m->body_mass[b];
    r.com_offset[0] = ux;
    r.com_offset[1] = uy;
    r.com_offset[2] = uz;
    for (int k = 0; k < 3; ++k) {
      m->body_ipos[3 * b + k] += r.com_offset[k];
      m->body_inertia[3 * b + k] *= 1.0 + ui;
    }
    r.inertia_factor = 1.0 + ui;
    out.push_back(r);
  }
  mj_setConst(m, d);
  return out;
}

}  // namespace legd::sim
