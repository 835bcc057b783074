#include "scenario.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "legd/estimator/host_estimator.hpp"
#include "metrics.hpp"

namespace legd::scenario {
namespace {

namespace fs = std::filesystem;
using config::MapReader;
using config::Value;

constexpr double kMaxTime = 1e5;  // [s] any time in a file
constexpr double kHuge = 1e9;     // bounds of free numbers (criteria)

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Eigen::Vector3d vec3(const Value& v, double lo, double hi) {
  if (v.list_size() != 3) v.fail("expected [x, y, z]");
  Eigen::Vector3d out;
  int i = 0;
  v.read_list([&](const Value& x) { out[i++] = x.as_double(lo, hi); });
  return out;
}

fs::path resolve(const Value& v, const fs::path& root) {
  const fs::path p = v.as_string();
  return p.is_absolute() ? p : root / p;
}

// The trigger's keys are read with the rest of the event's map; the trigger is made after
// the map's own check, so that a misspelt key is reported as such (not as a missing t).
struct TriggerKeys {
  std::optional<Value> t, at, delay;
};

TriggerKeys read_trigger_keys(MapReader& m) { return {m.optional("t"), m.optional("at"), m.optional("delay")}; }

Trigger make_trigger(const TriggerKeys& k, const Value& map) {
  if (k.t && k.at) k.at->fail("give either t (a time) or at (a foot event), not both");
  if (!k.t && !k.at) map.fail("missing 't' (a time [s]) or 'at' (a foot event)");
  Trigger tr;
  if (k.t) {
    tr.t = k.t->as_double(0.0, kMaxTime);
    if (k.delay) k.delay->fail("delay goes with at (a foot event); with t, change t");
    return tr;
  }
  k.at->read_map([&](MapReader& a) {
    tr.foot = foot_index(a.required("foot").as_choice({"LF", "RF", "LH", "RH"}));
    tr.event = a.required("event").as_choice({"lift_off", "touch_down"}) == "lift_off" ? FootEvent::kLiftOff
                                                                                       : FootEvent::kTouchDown;
    if (auto n = a.optional("nth")) tr.nth = static_cast<int>(n->as_int(1, 1000000));
    if (auto x = a.optional("after")) tr.after = x->as_double(0.0, kMaxTime);
  });
  if (k.delay) tr.delay = k.delay->as_double(0.0, kMaxTime);
  return tr;
}

void read_disturbance(const Value& d, Scenario& s) {
  TriggerKeys keys;
  std::string type;
  PushEvent push;
  PayloadEvent payload;
  ParamEvent param;
  d.read_map([&](MapReader& m) {
    keys = read_trigger_keys(m);
    type = m.required("type").as_choice({"push", "payload", "param"});
    if (type == "push") {
      push.duration = m.required("duration").as_double(0.0, kMaxTime);
      if (auto f = m.optional("force")) push.force = vec3(*f, -1e5, 1e5);
      if (auto f = m.optional("torque")) push.torque = vec3(*f, -1e5, 1e5);
    } else if (type == "payload") {
      payload.mass = m.required("mass").as_double(0.0, 1000.0);
      if (auto v = m.optional("p_B")) payload.p_B = vec3(*v, -10.0, 10.0);
    } else {
      param.name = m.required("name").as_string();
      param.value = m.required("value").as_double(-kHuge, kHuge);
      param.where = d.path();
    }
  });
  const Trigger at = make_trigger(keys, d);
  if (type == "push") {
    push.at = at;
    s.pushes.push_back(push);
  } else if (type == "payload") {
    payload.at = at;
    s.payloads.push_back(payload);
  } else {
    param.at = at;
    s.params.push_back(param);
  }
}

Metric read_metric(const Value& v) {
  Metric x;
  std::optional<Value> kind_at;
  v.read_map([&](MapReader& m) {
    x.name = m.required("name").as_string();
    const Value kind = m.required("kind");
    x.kind = kind.as_string();
    if (auto o = m.optional("of")) x.of = o->as_string();
    if (auto a = m.optional("along")) x.along = a->as_choice({"x", "y", "command"});
    if (auto f = m.optional("foot")) x.foot = foot_index(f->as_choice({"LF", "RF", "LH", "RH"}));
    if (auto f = m.optional("from")) x.from = f->as_double(0.0, kMaxTime);
    if (auto t = m.optional("to")) {
      if (!(t->node().IsScalar() && t->node().Scalar() == "end")) x.to = t->as_double(0.0, kMaxTime);
    }
    if (x.to < x.from) m.fail("to (" + fmt(x.to) + " s) is before from (" + fmt(x.from) + " s)");
    kind_at.emplace(kind);
  });
  // After the map's own check: a misspelt `of` is an unknown key, not a missing one.
  if (const std::string problem = metric_problem(x); !problem.empty()) kind_at->fail(problem);
  return x;
}

}  // namespace

int foot_index(std::string_view name) {
  for (int f = 0; f < kNumFeet; ++f)
    if (name == kFootNames[f]) return f;
  return -1;
}

std::string Trigger::describe() const {
  if (!by_foot()) return "t " + fmt(t) + " s";
  std::string out = std::string(kFootNames[foot]) + (event == FootEvent::kLiftOff ? " lift-off #" : " touch-down #") +
                    std::to_string(nth);
  if (after > 0.0) out += " after " + fmt(after) + " s";
  if (delay > 0.0) out += " + " + fmt(delay) + " s";
  return out;
}

Scenario parse_scenario(const Value& root, const fs::path& source_root, bool allow_sweep) {
  Scenario s;
  s.file = root.file();
  root.read_map([&](MapReader& m) {
    if (auto v = m.optional("name")) {
      s.name = v->as_string();
    } else {
      s.name = fs::path(s.file).stem().string();
    }
    const Value duration = m.required("duration");
    s.duration = duration.as_double(0.0025, kMaxTime);
    s.short_duration = s.duration;
    if (auto v = m.optional("short_duration")) s.short_duration = v->as_double(0.0025, kMaxTime);
    if (auto v = m.optional("seed")) s.seed = static_cast<std::uint64_t>(v->as_int(0, INT64_MAX));
    if (auto v = m.optional("initial_state")) s.initial_state = v->as_choice({"standing"});
    s.robot_config = source_root / "config/legd.yaml";
    if (auto v = m.optional("robot_config")) s.robot_config = resolve(*v, source_root);
    s.controller_config = source_root / "controllers/impedance_qp/impedance_qp.yaml";
    if (auto v = m.optional("controller_config")) s.controller_config = resolve(*v, source_root);
    if (auto v = m.optional("controller_params")) {
      v->read_list([&](const Value& p) {
        p.read_map([&](MapReader& pm) {
          const std::string name = pm.required("name").as_string();
          s.controller_params.emplace_back(name, pm.required("value").as_double(-kHuge, kHuge));
        });
      });
    }
    if (auto v = m.optional("state")) {
      s.state = v->as_choice({"truth", "estimated"}) == "estimated" ? StateSource::kEstimated : StateSource::kTruth;
    }
    if (auto v = m.optional("model_error")) {
      s.model_error.seed = s.seed;
      v->read_map([&](MapReader& e) {
        if (auto x = e.optional("mass")) s.model_error.mass = x->as_double(0.0, 0.9);
        if (auto x = e.optional("com")) s.model_error.com = x->as_double(0.0, 0.2);
        if (auto x = e.optional("inertia")) s.model_error.inertia = x->as_double(0.0, 0.9);
        if (auto x = e.optional("seed")) s.model_error.seed = static_cast<std::uint64_t>(x->as_int(0, INT64_MAX));
      });
    }
    if (auto v = m.optional("ground")) {
      v->read_map([&](MapReader& g) {
        if (auto x = g.optional("slope_deg")) s.ground.slope = x->as_double(-60.0, 60.0) * std::numbers::pi / 180.0;
        if (auto x = g.optional("slope_axis")) {
          const Eigen::Vector3d axis = vec3(*x, -1e3, 1e3);
          if (axis.norm() < 1e-6) x->fail("the slope axis must not be zero");
          s.ground.slope_axis = axis.normalized();
        }
        if (auto x = g.optional("friction")) s.ground.friction = x->as_double(0.01, 5.0);
        if (auto x = g.optional("impratio")) s.ground.impratio = x->as_double(1.0, 1000.0);
      });
    }
    if (auto v = m.optional("estimator")) {
      v->read_map([&](MapReader& e) {
        for (const auto& entry : e.entries()) {
          estimator::EstimatorParams probe;
          if (!estimator::set_param(probe, entry.name, 0.0))
            entry.key.fail("unknown estimator key '" + entry.name + "' (config/README.md lists them)");
          s.estimator[entry.name] = entry.name == "use_foot_height" ? (entry.value.as_bool() ? 1.0 : 0.0)
                                                                    : entry.value.as_double(-kHuge, kHuge);
        }
      });
    }
    if (auto v = m.optional("stop_on_fall")) s.stop_on_fall = v->as_bool();
    if (auto v = m.optional("commands")) {
      v->read_list([&](const Value& c) {
        CommandEvent e;
        TriggerKeys keys;
        c.read_map([&](MapReader& cm) {
          keys = read_trigger_keys(cm);
          e.walk = cm.required("mode").as_choice({"stand", "walk"}) == "walk";
          if (auto x = cm.optional("vx")) e.vx = x->as_double(-10.0, 10.0);
          if (auto x = cm.optional("vy")) e.vy = x->as_double(-10.0, 10.0);
          if (auto x = cm.optional("yaw_rate")) e.yaw_rate = x->as_double(-10.0, 10.0);
        });
        e.at = make_trigger(keys, c);
        s.commands.push_back(e);
      });
    }
    if (auto v = m.optional("disturbances")) v->read_list([&](const Value& d) { read_disturbance(d, s); });
    if (auto v = m.optional("compensation")) {
      v->read_list([&](const Value& c) {
        ParamEvent p;
        TriggerKeys keys;
        c.read_map([&](MapReader& cm) {
          keys = read_trigger_keys(cm);
          p.name = "compensation.enabled";
          p.value = cm.required("enabled").as_bool() ? 1.0 : 0.0;
          p.skip_if_absent = p.value == 0.0;
          p.where = c.path();
        });
        p.at = make_trigger(keys, c);
        s.params.push_back(p);
      });
    }
    if (auto v = m.optional("metrics")) {
      v->read_list([&](const Value& x) {
        Metric metric = read_metric(x);
        for (const Metric& other : s.metrics)
          if (other.name == metric.name) x.fail("metric '" + metric.name + "' is defined twice");
        s.metrics.push_back(metric);
      });
    }
    auto known = [&](const std::string& name) {
      for (const Metric& x : s.metrics)
        if (x.name == name) return true;
      return false;
    };
    if (auto v = m.optional("criteria")) {
      v->read_list([&](const Value& c) {
        Criterion x;
        c.read_map([&](MapReader& cm) {
          const Value metric = cm.required("metric");
          x.metric = metric.as_string();
          if (!known(x.metric)) metric.fail("unknown metric '" + x.metric + "' (not in metrics)");
          if (auto y = cm.optional("min")) x.min = y->as_double(-kHuge, kHuge);
          if (auto y = cm.optional("max")) x.max = y->as_double(-kHuge, kHuge);
          if (auto y = cm.optional("target")) x.target = y->as_double(-kHuge, kHuge);
          if (auto y = cm.optional("target_metric")) {
            x.target_metric = y->as_string();
            if (!known(x.target_metric)) y->fail("unknown metric '" + x.target_metric + "' (not in metrics)");
            if (x.target) y->fail("give target or target_metric, not both");
          }
          if (auto y = cm.optional("rel_tol")) x.rel_tol = y->as_double(0.0, kHuge);
          if (auto y = cm.optional("full_only")) x.full_only = y->as_bool();
        });
        const bool has_target = x.target || !x.target_metric.empty();
        if (has_target != x.rel_tol.has_value()) c.fail("a target needs rel_tol, and rel_tol a target");
        if (!x.min && !x.max && !has_target) c.fail("a criterion needs min, max or target");
        s.criteria.push_back(x);
      });
    }
    if (allow_sweep) (void)m.optional("sweep");  // read by the sweep reader
  });
  if (s.commands.empty()) s.commands.push_back({});
  return s;
}

Scenario load_scenario(const fs::path& file, const fs::path& source_root, bool allow_sweep) {
  return parse_scenario(config::parse_yaml_file(file), source_root, allow_sweep);
}

}  // namespace legd::scenario
