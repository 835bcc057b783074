#include "scenario.hpp"

#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace legd::scenario {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw std::runtime_error(file.string() + ": " + what);
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::filesystem::path& file, const char* key) {
  if (!n) return Eigen::Vector3d::Zero();
  if (!n.IsSequence() || n.size() != 3) fail(file, std::string(key) + ": expected [x, y, z]");
  return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()};
}

std::optional<double> opt(const YAML::Node& n) {
  if (!n) return std::nullopt;
  return n.as<double>();
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file, const std::filesystem::path& source_root) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    fail(file, e.what());
  }
  Scenario s;
  try {
    s.name = root["name"].as<std::string>(file.stem().string());
    s.duration = root["duration"].as<double>();
    s.short_duration = root["short_duration"].as<double>(s.duration);
    s.seed = root["seed"].as<std::uint64_t>(1);
    s.initial_state = root["initial_state"].as<std::string>("standing");
    auto path = [&](const char* key, const char* def) {
      std::filesystem::path p = root[key].as<std::string>(def);
      return p.is_absolute() ? p : source_root / p;
    };
    s.robot_config = path("robot_config", "config/legd.yaml");
    s.controller_config = path("controller_config", "controllers/impedance_qp/impedance_qp.yaml");
    for (const auto& c : root["commands"]) {
      CommandEvent e;
      e.t = c["t"].as<double>();
      const auto mode = c["mode"].as<std::string>();
      if (mode != "stand" && mode != "walk") fail(file, "commands: mode must be stand or walk");
      e.walk = mode == "walk";
      e.vx = c["vx"].as<double>(0.0);
      e.vy = c["vy"].as<double>(0.0);
      e.yaw_rate = c["yaw_rate"].as<double>(0.0);
      s.commands.push_back(e);
    }
    for (const auto& d : root["disturbances"]) {
      const auto type = d["type"].as<std::string>();
      if (type == "push") {
        PushEvent p;
        p.t = d["t"].as<double>();
        p.duration = d["duration"].as<double>();
        p.force = vec3(d["force"], file, "force");
        p.torque = vec3(d["torque"], file, "torque");
        s.pushes.push_back(p);
      } else if (type == "payload") {
        PayloadEvent p;
        p.t = d["t"].as<double>();
        p.mass = d["mass"].as<double>();
        p.p_B = vec3(d["p_B"], file, "p_B");
        s.payloads.push_back(p);
      } else {
        fail(file, "disturbances: type must be push or payload, got '" + type + "'");
      }
    }
    for (const auto& c : root["compensation"]) {
      s.compensation.push_back({c["t"].as<double>(), c["enabled"].as<bool>()});
    }
    for (const auto& m : root["metrics"]) {
      Metric x;
      x.name = m["name"].as<std::string>();
      x.kind = m["kind"].as<std::string>();
      x.from = m["from"].as<double>(0.0);
      if (m["to"] && m["to"].as<std::string>() != "end") x.to = m["to"].as<double>();
      s.metrics.push_back(x);
    }
    for (const auto& c : root["criteria"]) {
      Criterion x;
      x.metric = c["metric"].as<std::string>();
      x.min = opt(c["min"]);
      x.max = opt(c["max"]);
      x.target = opt(c["target"]);
      x.rel_tol = opt(c["rel_tol"]);
      if (x.target.has_value() != x.rel_tol.has_value()) fail(file, "criteria: target needs rel_tol");
      bool known = false;
      for (const auto& m : s.metrics) known = known || m.name == x.metric;
      if (!known) fail(file, "criteria: unknown metric '" + x.metric + "'");
      s.criteria.push_back(x);
    }
  } catch (const YAML::Exception& e) {
    fail(file, e.what());
  }
  if (s.duration <= 0.0 || s.short_duration <= 0.0) fail(file, "duration must be > 0");
  if (s.initial_state != "standing") fail(file, "initial_state: only 'standing' is supported");
  if (s.commands.empty()) s.commands.push_back({});
  return s;
}

}  // namespace legd::scenario
