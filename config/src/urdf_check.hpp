#pragma once
// Private: the facts of a URDF that the loader checks the YAML file against.

#include "legd/config/yaml_reader.hpp"

#include <filesystem>
#include <map>
#include <string>

namespace legd::config::detail {

struct UrdfJoint {
  std::string type;            ///< "revolute", "continuous", "fixed", ...
  bool movable = false;        ///< neither fixed nor unknown
  bool has_limits = false;     ///< a <limit> element was given
  double lower = 0.0;          ///< [rad] (revolute only)
  double upper = 0.0;          ///< [rad]
  double effort = 0.0;         ///< [Nm]; 0 when not given
  double velocity = 0.0;       ///< [rad/s]; 0 when not given
};

struct UrdfFacts {
  std::string robot_name;
  std::map<std::string, UrdfJoint> joints;  ///< every joint, by name
};

/// Parses the URDF at `urdf` with urdfdom. Problems (missing file, XML or URDF errors,
/// whose urdfdom messages are captured) are reported at `where` (the YAML key naming the
/// file), naming the URDF file too.
UrdfFacts read_urdf(const std::filesystem::path& urdf, const Value& where);

}  // namespace legd::config::detail
