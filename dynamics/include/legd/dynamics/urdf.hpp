#pragma once
// URDF front end (target legd::dynamics_urdf). Not real-time safe: reads files, allocates,
// throws. urdfdom parses the XML; the checks and the tree building are ours.
//
// Not thread-safe: urdfdom's messages are captured by swapping console_bridge's global
// output handler for the duration of the parse. Call it from one thread at configure time.
//
// Rules (docs/dynamics.md):
//   * joints of type revolute and continuous become revolute joints; fixed joints are merged
//     into the moving body they hang from (their link stays reachable as a Frame);
//     prismatic, planar and floating joints are refused.
//   * every revolute/continuous joint must state its <axis> (URDF's silent default 1 0 0 is
//     refused), and it must be non-zero;
//   * every moving body (a link moved by a joint, or a floating root, together with the
//     links fixed to it) needs mass: a URDF <inertial> somewhere on it;
//   * all links must form one tree.
//   * body order: depth first from the root, children in the order their joints appear in
//     the file. For ANYmal written LF, RF, LH, RH that gives v = [base, LF_HAA, LF_HFE,
//     LF_KFE, RF_..., LH_..., RH_...].

#include <stdexcept>
#include <string>

#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Thrown for a URDF that cannot be used; what() names the file, the element and the reason.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct UrdfOptions {
  bool floating_base = true;  ///< free joint on the root link; false: the root is the world
};

/// Builds a model from a URDF file. Throws UrdfError.
Model model_from_urdf_file(const std::string& path, const UrdfOptions& options = {});

/// Builds a model from URDF text; `source` names it in error messages. Throws UrdfError.
Model model_from_urdf_string(const std::string& xml, const UrdfOptions& options = {},
                             const std::string& source = "<string>");

}  // namespace legd::dynamics
