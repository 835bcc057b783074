#pragma once
// Programmatic model construction. Not real-time safe (allocates, throws).
//
// Works on *links* like a URDF: the root link, links attached by a revolute joint (each
// becomes a body) and links attached by a fixed joint (merged into the body they hang
// from, inertia included, and kept as a Frame of the same name). Links must be added
// parent first, which makes the body order topological by construction.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "legd/dynamics/model.hpp"

namespace legd::dynamics {

/// Mass properties of one link: mass [kg], centre of mass in the link frame [m], and the
/// rotational inertia about the centre of mass in link axes [kg m^2].
struct LinkInertia {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();
};

/// A rigid transform X_AB: orientation R_AB and origin p_AB of frame B in frame A.
struct Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

class ModelBuilder {
 public:
  /// Starts a model whose root link is `root_name`. A floating root gets a free joint (it
  /// must end up with mass, its own or from fixed links); a fixed root is the world itself
  /// (its inertia is ignored).
  ModelBuilder(std::string root_name, bool floating_base,
               std::optional<LinkInertia> root_inertia = std::nullopt);

  /// Adds link `link` attached to `parent_link` by revolute joint `joint`, whose frame is
  /// X_PJ in the parent link's frame and whose axis (any non-zero length) is in the joint
  /// frame. The link frame is the joint frame. Throws std::invalid_argument on bad input.
  void add_revolute(const std::string& joint, const std::string& parent_link,
                    const std::string& link, const Transform& X_PJ,
                    const Eigen::Vector3d& axis, const LinkInertia& inertia);

  /// Adds link `link` rigidly attached to `parent_link` at X_PL; merged into the parent's
  /// body. Its inertia, if any, is added to that body's.
  void add_fixed(const std::string& joint, const std::string& parent_link,
                 const std::string& link, const Transform& X_PL,
                 const std::optional<LinkInertia>& inertia = std::nullopt);

  /// Adds an extra named frame at X_LF on link `link`.
  void add_frame(const std::string& name, const std::string& link, const Transform& X_LF);

  void set_gravity(const Eigen::Vector3d& g_W) { gravity_ = g_W; }

  [[nodiscard]] bool has_link(const std::string& link) const { return links_.count(link) != 0; }

  /// Validates and returns the model. Throws std::invalid_argument if a moving body has
  /// no mass or a non-positive-definite rotational inertia, or if names repeat.
  [[nodiscard]] Model build() const;

 private:
  struct LinkRef {
    int body;       // -1 = world (fixed-base root)
    Transform X_BL; // link frame in the body frame
  };
  struct BodyDef {
    std::string name, joint;
    int parent;
    JointType type;
    Transform X_PJ;
    Eigen::Vector3d axis;
    LinkInertia inertia;
  };
  const LinkRef& link_ref(const std::string& link, const std::string& context) const;
  void add_link_name(const std::string& link, const LinkRef& ref);

  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
  bool floating_;
  std::vector<BodyDef> bodies_;
  std::vector<Frame> frames_;
  std::unordered_map<std::string, LinkRef> links_;
};

/// Combines two inertias given in the same frame (masses add, Steiner about the new com).
LinkInertia combine(const LinkInertia& a, const LinkInertia& b);

/// The inertia of a link expressed in another frame: X_AL maps link coordinates into A.
LinkInertia transformed(const LinkInertia& in_L, const Transform& X_AL);

}  // namespace legd::dynamics
