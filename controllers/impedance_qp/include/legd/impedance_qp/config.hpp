#pragma once
// The plugin's YAML file (impedance_qp.yaml documents every key, its unit and range).
// Not real-time safe: reads a file, allocates, throws.

#include <string>

#include "legd/impedance_qp/controller.hpp"
#include "legd/impedance_qp/ground.hpp"
#include "legd/locomotion/static_walk.hpp"

namespace legd::impedance_qp {

struct PluginConfig {
  ControllerSettings controller;
  locomotion::WalkSettings gait;
  GroundSettings ground;  ///< the walk's ground plane: normal contact.normal, terrain.*
};

/// Reads `path` (empty: all defaults). Unknown keys, wrong types and values out of range
/// throw std::runtime_error with "<file>:<line>:<col>: <key>: <reason>".
PluginConfig load_config(const std::string& path);

}  // namespace legd::impedance_qp
