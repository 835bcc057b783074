#pragma once
// The HQP plugin's YAML file (hqp.yaml documents every key, its unit and range). Read with
// legd::config's checked reader: unknown keys, wrong types and values out of range throw
// legd::config::ConfigError "<file>:<line>:<col>: <key>: <reason>". Not real-time safe.

#include <string>

#include "legd/hqp/controller.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace legd::hqp {

struct PluginConfig {
  HqpSettings controller;
  locomotion::WalkSettings gait;
};

/// Reads `path` (empty: all defaults).
PluginConfig load_config(const std::string& path);

}  // namespace legd::hqp
