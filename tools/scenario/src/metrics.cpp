#include "metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "legd/controller/plugin_api.h"

namespace legd::scenario {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::string fmt(double v, const char* f = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---- signals (the `of:` of a statistic) ------------------------------------------------

struct Signal {
  std::string_view name;
  const char* unit;
  double (*get)(const Sample&, double kp_z);
  bool needs_kp_z = false;
};

constexpr Signal kSignals[] = {
    {"e_x", "mm", [](const Sample& s, double) { return 1e3 * s.e_p[0]; }},
    {"e_y", "mm", [](const Sample& s, double) { return 1e3 * s.e_p[1]; }},
    {"e_z", "mm", [](const Sample& s, double) { return 1e3 * s.e_p[2]; }},
    {"e_roll", "deg", [](const Sample& s, double) { return kDeg * s.e_o[0]; }},
    {"e_pitch", "deg", [](const Sample& s, double) { return kDeg * s.e_o[1]; }},
    {"e_yaw", "deg", [](const Sample& s, double) { return kDeg * s.e_o[2]; }},
    {"fhat_x", "N", [](const Sample& s, double) { return s.fhat[0]; }},
    {"fhat_y", "N", [](const Sample& s, double) { return s.fhat[1]; }},
    {"fhat_z", "N", [](const Sample& s, double) { return s.fhat[2]; }},
    {"fhat_roll", "Nm", [](const Sample& s, double) { return s.fhat[3]; }},
    {"fhat_pitch", "Nm", [](const Sample& s, double) { return s.fhat[4]; }},
    {"fhat_yaw", "Nm", [](const Sample& s, double) { return s.fhat[5]; }},
    {"kz_ez", "N", [](const Sample& s, double kp_z) { return kp_z * s.e_p[2]; }, true},
    {"qp_cost", "", [](const Sample& s, double) { return s.qp_cost; }},
    {"qp_iterations", "", [](const Sample& s, double) { return static_cast<double>(s.qp_iterations); }},
    {"base_z", "m", [](const Sample& s, double) { return s.p_G.z(); }},
    {"v_x", "m/s", [](const Sample& s, double) { return s.v.x(); }},
    {"v_y", "m/s", [](const Sample& s, double) { return s.v.y(); }},
    {"yaw_rate", "rad/s", [](const Sample& s, double) { return s.omega_z; }},
};

const Signal* find_signal(std::string_view name) {
  for (const Signal& s : kSignals)
    if (s.name == name) return &s;
  return nullptr;
}

// ---- kinds -----------------------------------------------------------------------------

enum class Needs { kNothing, kOf, kAlong, kFootOptional };

struct Kind {
  std::string_view name;
  Needs needs;
  std::string_view shorthand_stat = {};  // the old shorthands: stat and signal
  std::string_view shorthand_of = {};
};

constexpr Kind kKinds[] = {
    {"mean", Needs::kOf},
    {"abs_mean", Needs::kOf},
    {"rms", Needs::kOf},
    {"max", Needs::kOf},
    {"min", Needs::kOf},
    {"abs_max", Needs::kOf},
    {"ez_mean", Needs::kNothing, "mean", "e_z"},
    {"abs_ez_mean", Needs::kNothing, "abs_mean", "e_z"},
    {"ez_rms", Needs::kNothing, "rms", "e_z"},
    {"kz_ez_mean", Needs::kNothing, "mean", "kz_ez"},
    {"fhat_z_mean", Needs::kNothing, "mean", "fhat_z"},
    {"position_error_rms", Needs::kNothing},
    {"orientation_error_rms", Needs::kNothing},
    {"speed", Needs::kNothing},
    {"distance", Needs::kAlong},
    {"speed_along_command", Needs::kNothing},
    {"command_speed", Needs::kNothing},
    {"speed_ratio", Needs::kNothing},
    {"heading_drift", Needs::kNothing},
    {"heading_drift_rate", Needs::kNothing},
    {"slip", Needs::kFootOptional},
    {"slip_path", Needs::kFootOptional},
    {"stance_lost", Needs::kFootOptional},
    {"fall", Needs::kNothing},
    {"fall_time", Needs::kNothing},
    {"qp_failures", Needs::kNothing},
    {"unknown_weight", Needs::kNothing},
    {"estimate_velocity_error_rms", Needs::kNothing},
};

const Kind* find_kind(std::string_view name) {
  for (const Kind& k : kKinds)
    if (k.name == name) return &k;
  return nullptr;
}

template <class T>
std::string list_of(const T& items) {
  std::string out;
  for (const auto& x : items) out += (out.empty() ? "" : ", ") + std::string(x.name);
  return out;
}

Figure value(double v, const char* unit) {
  Figure f;
  f.value = v;
  f.unit = unit;
  return f;
}

Figure without_value(Figure::State state, std::string why) {
  Figure f;
  f.state = state;
  f.note = std::move(why);
  return f;
}
Figure not_applicable(std::string why) { return without_value(Figure::State::kNotApplicable, std::move(why)); }
Figure unavailable(std::string why) { return without_value(Figure::State::kUnavailable, std::move(why)); }
Figure error(std::string why) { return without_value(Figure::State::kError, std::move(why)); }

Figure statistic(std::string_view stat, const Signal& sig, std::span<const Sample> w, const RunContext& ctx) {
  if (sig.needs_kp_z && !ctx.kp_z) {
    return unavailable(std::string(sig.name) + " needs the plugin parameter torso.kp_z, which plugin '" + ctx.plugin +
                       "' does not declare");
  }
  const double kp_z = ctx.kp_z.value_or(0.0);
  double acc = 0.0;
  double best = stat == "min" ? INFINITY : -INFINITY;
  for (const Sample& s : w) {
    const double x = sig.get(s, kp_z);
    if (stat == "mean") acc += x;
    if (stat == "abs_mean") acc += std::abs(x);
    if (stat == "rms") acc += x * x;
    if (stat == "max") best = std::max(best, x);
    if (stat == "min") best = std::min(best, x);
    if (stat == "abs_max") best = std::max(best, std::abs(x));
  }
  const double n = static_cast<double>(w.size());
  double v = best;
  if (stat == "mean" || stat == "abs_mean") v = acc / n;
  if (stat == "rms") v = std::sqrt(acc / n);
  return value(v, sig.unit);
}

// The heading-frame command of sample s as a ground-frame unit direction and its speed.
double command_direction(const Sample& s, Eigen::Vector2d& dir) {
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const Eigen::Vector2d v(c * s.cmd_vx - sn * s.cmd_vy, sn * s.cmd_vx + c * s.cmd_vy);
  const double speed = s.walk ? v.norm() : 0.0;
  if (speed > 1e-12) dir = v / speed;
  return speed;
}

// Displacement along `along` while not fallen (a tumble is not travel), and the
// commanded distance (for along = command).
void travel(std::span<const Sample> w, std::string_view along, double& distance, double& commanded) {
  distance = commanded = 0.0;
  for (std::size_t k = 1; k < w.size(); ++k) {
    const Sample& a = w[k - 1];
    const Sample& b = w[k];
    const Eigen::Vector2d d = (b.p_G - a.p_G).head<2>();
    Eigen::Vector2d dir(1.0, 0.0);
    if (along == "y") dir = Eigen::Vector2d(0.0, 1.0);
    if (along == "command") {
      const double speed = command_direction(a, dir);
      commanded += speed * (b.t - a.t);
      if (speed <= 1e-12) continue;
    }
    if (a.fallen || b.fallen) continue;
    distance += d.dot(dir);
  }
}

}  // namespace

std::span<const std::string_view> signal_names() {
  static const auto names = [] {
    std::vector<std::string_view> v;
    for (const Signal& s : kSignals) v.push_back(s.name);
    return v;
  }();
  return names;
}

std::span<const std::string_view> kind_names() {
  static const auto names = [] {
    std::vector<std::string_view> v;
    for (const Kind& k : kKinds) v.push_back(k.name);
    return v;
  }();
  return names;
}

std::string metric_problem(const Metric& m) {
  const Kind* k = find_kind(m.kind);
  if (k == nullptr) return "unknown metric kind '" + m.kind + "' (kinds: " + list_of(kKinds) + ")";
  if (k->needs == Needs::kOf) {
    if (m.of.empty()) return "kind " + m.kind + " needs 'of: <signal>' (signals: " + list_of(kSignals) + ")";
    if (find_signal(m.of) == nullptr) return "unknown signal '" + m.of + "' (signals: " + list_of(kSignals) + ")";
  } else if (!m.of.empty()) {
    return "kind " + m.kind + " takes no 'of'";
  }
  if ((k->needs == Needs::kAlong) != !m.along.empty())
    return k->needs == Needs::kAlong ? "kind distance needs 'along: x | y | command'"
                                     : "kind " + m.kind + " takes no 'along'";
  if (m.foot >= 0 && k->needs != Needs::kFootOptional) return "kind " + m.kind + " takes no 'foot'";
  return {};
}

Figure compute(const Metric& m, std::span<const Sample> samples, const RunContext& ctx) {
  const Kind* kind = find_kind(m.kind);
  if (kind == nullptr) return error("unknown metric kind '" + m.kind + "'");
  const double to = std::min(m.to, ctx.end);
  if (m.from > ctx.stopped_at + 1e-9 && ctx.stopped_at < ctx.end - 1e-9) {
    return not_applicable("not reached: the run ended at " + fmt(ctx.stopped_at) + " s (fallen)");
  }
  std::size_t first = 0;
  while (first < samples.size() && samples[first].t < m.from - 1e-9) ++first;
  std::size_t last = first;
  while (last < samples.size() && samples[last].t <= to + 1e-9) ++last;
  const std::span<const Sample> w = samples.subspan(first, last - first);
  if (w.size() < 2) return error("window [" + fmt(m.from) + ", " + fmt(to) + "] s holds fewer than 2 samples");
  const Sample& a = w.front();
  const Sample& b = w.back();
  const double span = b.t - a.t;

  if (!kind->shorthand_stat.empty()) return statistic(kind->shorthand_stat, *find_signal(kind->shorthand_of), w, ctx);
  if (kind->needs == Needs::kOf) return statistic(m.kind, *find_signal(m.of), w, ctx);

  const std::string_view k = m.kind;
  if (k == "position_error_rms" || k == "orientation_error_rms") {
    const bool pos = k == "position_error_rms";
    double acc = 0.0;
    for (const Sample& s : w) {
      const auto& e = pos ? s.e_p : s.e_o;
      acc += e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    }
    const double rms = std::sqrt(acc / static_cast<double>(w.size()));
    return pos ? value(1e3 * rms, "mm") : value(kDeg * rms, "deg");
  }
  if (k == "speed") return value((b.p - a.p).head<2>().norm() / span, "m/s");
  if (k == "distance") {
    double d = 0.0, c = 0.0;
    travel(w, m.along, d, c);
    return value(d, "m");
  }
  if (k == "speed_along_command" || k == "command_speed" || k == "speed_ratio") {
    double d = 0.0, c = 0.0;
    travel(w, "command", d, c);
    if (k == "speed_along_command") return value(d / span, "m/s");
    if (k == "command_speed") return value(c / span, "m/s");
    if (c < 0.01 * span) return not_applicable("the commanded planar speed is below 0.01 m/s");
    return value(d / c, "ratio");
  }
  if (k == "heading_drift" || k == "heading_drift_rate") {
    const double drift = kDeg * std::abs((b.yaw - a.yaw) - (b.yaw_cmd - a.yaw_cmd));
    return k == "heading_drift" ? value(drift, "deg") : value(drift / (span / 60.0), "deg/min");
  }
  if (k == "slip" || k == "slip_path") {
    // Per foot and contact (a run of ticks in true contact, not fallen): the slide of its
    // contact point, the integral of the slip velocity. slip sums the net slide of each
    // contact (where the foot left the ground relative to where it landed, rolling
    // excluded); slip_path the path length (with the soft contacts' back-and-forth creep).
    double total = 0.0;
    for (int f = 0; f < kNumFeet; ++f) {
      if (m.foot >= 0 && m.foot != f) continue;
      const auto i = static_cast<std::size_t>(f);
      Eigen::Vector2d slide = Eigen::Vector2d::Zero();
      for (std::size_t j = 1; j < w.size(); ++j) {
        const bool in_contact = w[j].touch[i] && !w[j].fallen;
        if (in_contact) {
          const Eigen::Vector2d d = w[j].slip[i].head<2>() * (w[j].t - w[j - 1].t);
          if (k == "slip_path") total += d.norm();
          slide += d;
        }
        if (!in_contact || j + 1 == w.size()) {
          total += k == "slip" ? slide.norm() : 0.0;
          slide.setZero();
        }
      }
    }
    return value(1e3 * total, "mm");
  }
  if (k == "stance_lost") {
    // The share of planned-stance foot-ticks in which the foot does not touch the ground.
    double planned = 0.0, lost = 0.0;
    for (const Sample& s : w) {
      if (s.fallen || s.update_status < 0) continue;
      for (std::size_t f = 0; f < kNumFeet; ++f) {
        if ((m.foot >= 0 && static_cast<std::size_t>(m.foot) != f) || !s.planned[f]) continue;
        planned += 1.0;
        lost += s.touch[f] ? 0.0 : 1.0;
      }
    }
    if (planned == 0.0) return not_applicable("no planned stance (the plugin reports no contacts)");
    return value(100.0 * lost / planned, "%");
  }
  if (k == "fall") {
    for (const Sample& s : w)
      if (s.fallen) return value(1.0, "bool");
    return value(0.0, "bool");
  }
  if (k == "fall_time") {
    for (const Sample& s : w)
      if (s.fallen) return value(s.t, "s");
    return not_applicable("no fall");
  }
  if (k == "qp_failures") {
    double n = 0.0;
    for (const Sample& s : w) {
      if (s.update_status < 0) continue;  // not active yet
      const bool qp_failed = s.qp_status != LEGD_QP_OPTIMAL && s.qp_status != LEGD_QP_NOT_RUN;
      n += (qp_failed || s.update_status != LEGD_STATUS_OK) ? 1.0 : 0.0;
    }
    return value(n, "ticks");
  }
  if (k == "unknown_weight") {
    double acc = 0.0;
    for (const Sample& s : w) acc += s.unknown_weight;
    return value(acc / static_cast<double>(w.size()), "N");
  }
  if (k == "estimate_velocity_error_rms") {
    double acc = 0.0;
    for (const Sample& s : w) acc += (s.v_est - s.v).squaredNorm();
    return value(std::sqrt(acc / static_cast<double>(w.size())), "m/s");
  }
  return error("metric kind '" + m.kind + "' is not computed (a bug)");
}

Verdict judge(const Scenario& s, std::span<const NamedFigure> figures, bool short_run) {
  Verdict v;
  auto find = [&](const std::string& name) -> const Figure* {
    for (const auto& f : figures)
      if (f.name == name) return &f.figure;
    return nullptr;
  };
  auto fail = [&](std::string text) {
    v.pass = false;
    v.failures.push_back(std::move(text));
  };
  for (const Criterion& c : s.criteria) {
    if (c.full_only && short_run) {
      v.notes.push_back(c.metric + ": its criterion is judged in the full run only");
      continue;
    }
    const Figure* f = find(c.metric);
    if (f == nullptr) {
      fail(c.metric + ": not computed");
      continue;
    }
    if (f->state == Figure::State::kError || f->state == Figure::State::kUnavailable) {
      fail(c.metric + ": cannot be computed: " + f->note);
      continue;
    }
    if (f->state == Figure::State::kNotApplicable) {
      v.notes.push_back(c.metric + ": n/a (" + f->note + "), its criterion not applied");
      continue;
    }
    const double x = f->value;
    const std::string head = c.metric + " = " + fmt(x) + " " + f->unit;
    if (c.max && !(x <= *c.max)) fail(head + " > max " + fmt(*c.max) + " (by " + fmt(x - *c.max) + ")");
    if (c.min && !(x >= *c.min)) fail(head + " < min " + fmt(*c.min) + " (by " + fmt(*c.min - x) + ")");
    if (c.target || !c.target_metric.empty()) {
      double target = c.target.value_or(0.0);
      std::string of;
      if (!c.target_metric.empty()) {
        const Figure* t = find(c.target_metric);
        if (t == nullptr || !t->ok()) {
          fail(c.metric + ": its target " + c.target_metric + " cannot be computed" + (t ? ": " + t->note : ""));
          continue;
        }
        target = t->value;
        of = " (" + c.target_metric + ")";
      }
      const double tol = *c.rel_tol * std::abs(target);
      if (!(std::abs(x - target) <= tol)) {
        fail(head + " not within " + fmt(tol) + " of " + fmt(target) + of + " (off by " + fmt(std::abs(x - target)) +
             ")");
      }
    }
  }
  return v;
}

std::string diagnose(std::span<const Sample> samples) {
  std::vector<std::pair<double, std::string>> parts;  // (time, what), sorted at the end
  std::size_t fall = samples.size();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].fallen) {
      fall = k;
      break;
    }
  }
  const std::size_t end = fall < samples.size() ? fall + 1 : samples.size();
  for (std::size_t k = 0; k < end; ++k) {
    const Sample& s = samples[k];
    if (s.update_status > 0 || (s.qp_status != LEGD_QP_OPTIMAL && s.qp_status != LEGD_QP_NOT_RUN)) {
      parts.emplace_back(s.t, "QP/update failed first at " + fmt(s.t, "%.3f") + " s (qp_status " +
                                  std::to_string(s.qp_status) + ", update " + std::to_string(s.update_status) + ")");
      break;
    }
  }
  // A planned-stance foot off the ground for 10 ticks (25 ms) or more.
  std::array<int, kNumFeet> off{};
  bool said = false;
  for (std::size_t k = 0; k < end && !said; ++k) {
    for (int f = 0; f < kNumFeet && !said; ++f) {
      const auto i = static_cast<std::size_t>(f);
      off[i] = (samples[k].planned[i] && !samples[k].touch[i]) ? off[i] + 1 : 0;
      if (off[i] == 10) {
        parts.emplace_back(samples[k - 9].t, std::string("planned-stance ") + kFootNames[f] + " off the ground from " +
                                                 fmt(samples[k - 9].t, "%.3f") + " s");
        said = true;
      }
    }
  }
  // The pushes before the fall (or the end).
  for (std::size_t k = 0; k < end; ++k) {
    if (samples[k].push.isZero() || (k > 0 && samples[k - 1].push == samples[k].push)) continue;
    std::size_t last = k;
    while (last + 1 < samples.size() && samples[last + 1].push == samples[k].push) ++last;
    const Eigen::Vector3d& f = samples[k].push;
    parts.emplace_back(samples[k].t - 2e-9, "pushed (" + fmt(f.x(), "%g") + ", " + fmt(f.y(), "%g") + ", " +
                                                fmt(f.z(), "%g") + ") N from " + fmt(samples[k].t, "%.3f") + " to " +
                                                fmt(samples[last].t, "%.3f") + " s");
  }
  if (fall < samples.size()) {
    const Sample& s = samples[fall];
    // The torso height error in the second before the first trouble (a failed QP, a
    // stance foot off the ground, the fall): the rise of issue 11's pattern, not the
    // collapse that follows.
    double trouble = s.t;
    for (const auto& [t, what] : parts)
      if (what.rfind("pushed", 0) != 0) trouble = std::min(trouble, t);
    double peak = 0.0, peak_t = trouble;
    for (std::size_t k = 0; k <= fall; ++k) {
      if (samples[k].t < trouble - 1.0 || samples[k].t > trouble + 1e-9) continue;
      if (std::abs(samples[k].e_p[2]) > std::abs(peak)) {
        peak = samples[k].e_p[2];
        peak_t = samples[k].t;
      }
    }
    parts.emplace_back(peak_t - 1e-9, "e_z " + fmt(1e3 * peak, "%+.1f") + " mm at " + fmt(peak_t, "%.3f") +
                                          " s (largest in the second before)");
    std::string cause;
    if (s.fallen & kFallBase) cause += "base";
    if (s.fallen & kFallLegs) cause += std::string(cause.empty() ? "" : " and ") + "thigh/shank";
    cause += s.fallen & (kFallBase | kFallLegs) ? " on the ground" : "";
    if (s.fallen & kFallHeight) cause += std::string(cause.empty() ? "" : ", ") + "base below 0.25 m";
    std::string stance;
    for (int f = 0; f < kNumFeet; ++f)
      if (s.planned[static_cast<std::size_t>(f)]) stance += std::string(stance.empty() ? "" : " ") + kFootNames[f];
    parts.emplace_back(s.t + 1e-9, "fell at " + fmt(s.t, "%.3f") + " s (" + cause + "; planned stance " +
                                       (stance.empty() ? "none" : stance) + ")");
  }
  std::stable_sort(parts.begin(), parts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p.second;
  return out;
}

}  // namespace legd::scenario
