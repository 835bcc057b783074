#include "legd/dynamics/builder.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <set>
#include <stdexcept>

#include "legd/dynamics/spatial.hpp"

namespace legd::dynamics {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("legd::dynamics::ModelBuilder: " + what);
}

Transform compose(const Transform& X_AB, const Transform& X_BC) {
  Transform X_AC;
  X_AC.R = X_AB.R * X_BC.R;
  X_AC.p = X_AB.p + X_AB.R * X_BC.p;
  return X_AC;
}

void check_inertia(const LinkInertia& in, const std::string& who) {
  if (!(in.mass >= 0.0) || !in.com.allFinite() || !in.I_com.allFinite()) {
    fail(who + ": mass properties must be finite and the mass non-negative");
  }
  if ((in.I_com - in.I_com.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + in.I_com.norm())) {
    fail(who + ": rotational inertia is not symmetric");
  }
}

}  // namespace

LinkInertia combine(const LinkInertia& a, const LinkInertia& b) {
  LinkInertia r;
  r.mass = a.mass + b.mass;
  if (r.mass <= 0.0) return r;
  r.com = (a.mass * a.com + b.mass * b.com) / r.mass;
  const Eigen::Vector3d da = a.com - r.com, db = b.com - r.com;
  const Eigen::Matrix3d Id = Eigen::Matrix3d::Identity();
  r.I_com = a.I_com + a.mass * (da.squaredNorm() * Id - da * da.transpose()) + b.I_com +
            b.mass * (db.squaredNorm() * Id - db * db.transpose());
  return r;
}

LinkInertia transformed(const LinkInertia& in_L, const Transform& X_AL) {
  LinkInertia r;
  r.mass = in_L.mass;
  r.com = X_AL.p + X_AL.R * in_L.com;
  r.I_com = X_AL.R * in_L.I_com * X_AL.R.transpose();
  return r;
}

ModelBuilder::ModelBuilder(std::string root_name, bool floating_base,
                           std::optional<LinkInertia> root_inertia)
    : floating_(floating_base) {
  if (root_name.empty()) fail("the root link needs a name");
  if (floating_base) {
    const LinkInertia in = root_inertia.value_or(LinkInertia{});
    check_inertia(in, "root link '" + root_name + "'");
    bodies_.push_back(BodyDef{root_name, root_name + "_floating", -1, JointType::kFree,
                              Transform{}, Eigen::Vector3d::Zero(), in});
    add_link_name(root_name, LinkRef{0, Transform{}});
  } else {
    add_link_name(root_name, LinkRef{-1, Transform{}});
  }
}

const ModelBuilder::LinkRef& ModelBuilder::link_ref(const std::string& link,
                                                    const std::string& context) const {
  const auto it = links_.find(link);
  if (it == links_.end()) fail(context + ": parent link '" + link + "' has not been added");
  return it->second;
}

void ModelBuilder::add_link_name(const std::string& link, const LinkRef& ref) {
  if (link.empty()) fail("a link needs a name");
  if (!links_.emplace(link, ref).second) fail("link '" + link + "' added twice");
  frames_.push_back(Frame{link, ref.body, ref.X_BL.R, ref.X_BL.p});
}

void ModelBuilder::add_revolute(const std::string& joint, const std::string& parent_link,
                                const std::string& link, const Transform& X_PJ,
                                const Eigen::Vector3d& axis, const LinkInertia& inertia) {
  const std::string who = "revolute joint '" + joint + "'";
  if (!(axis.norm() > 1e-12) || !axis.allFinite()) fail(who + ": axis must be non-zero");
  check_inertia(inertia, "link '" + link + "'");
  for (const auto& b : bodies_) {
    if (b.joint == joint) fail("joint '" + joint + "' added twice");
  }
  const LinkRef parent = link_ref(parent_link, who);
  const Transform X_BJ = compose(parent.X_BL, X_PJ);
  bodies_.push_back(BodyDef{link, joint, parent.body, JointType::kRevolute, X_BJ,
                            axis.normalized(), inertia});
  add_link_name(link, LinkRef{static_cast<int>(bodies_.size()) - 1, Transform{}});
}

void ModelBuilder::add_fixed(const std::string& joint, const std::string& parent_link,
                             const std::string& link, const Transform& X_PL,
                             const std::optional<LinkInertia>& inertia) {
  const std::string who = "fixed joint '" + joint + "'";
  const LinkRef parent = link_ref(parent_link, who);
  const Transform X_BL = compose(parent.X_BL, X_PL);
  if (inertia && parent.body >= 0) {
    check_inertia(*inertia, "link '" + link + "'");
    auto& body = bodies_[static_cast<std::size_t>(parent.body)];
    body.inertia = combine(body.inertia, transformed(*inertia, X_BL));
  }
  add_link_name(link, LinkRef{parent.body, X_BL});
}

void ModelBuilder::add_frame(const std::string& name, const std::string& link,
                             const Transform& X_LF) {
  const LinkRef ref = link_ref(link, "frame '" + name + "'");
  for (const auto& f : frames_) {
    if (f.name == name) fail("frame '" + name + "' added twice");
  }
  const Transform X_BF = compose(ref.X_BL, X_LF);
  frames_.push_back(Frame{name, ref.body, X_BF.R, X_BF.p});
}

Model ModelBuilder::build() const {
  Model m;
  m.floating_base = floating_;
  m.gravity = gravity_;
  m.nbodies = static_cast<int>(bodies_.size());
  const auto nb = bodies_.size();
  m.body_names.resize(nb);
  m.joint_names.resize(nb);
  m.parent.resize(nb);
  m.joint_type.resize(nb);
  m.q_index.resize(nb);
  m.v_index.resize(nb);
  m.joint_nv.resize(nb);
  m.R_PJ.resize(nb);
  m.p_PJ.resize(nb);
  m.axis.resize(nb);
  m.K1.resize(nb);
  m.K2.resize(nb);
  m.mass.resize(nb);
  m.com.resize(nb);
  m.I_com.resize(nb);
  int nq = 0, nv = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const BodyDef& b = bodies_[i];
    const std::string who = "body '" + b.name + "' (joint '" + b.joint + "')";
    if (!(b.inertia.mass > 0.0)) {
      fail(who + " has no mass: neither its link nor a link fixed to it has mass properties "
                 "(a URDF <inertial>); every moving body needs them");
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(b.inertia.I_com);
    if (eig.eigenvalues().minCoeff() < -1e-12 * (1.0 + b.inertia.I_com.norm())) {
      fail(who + " has a rotational inertia that is not positive semi-definite");
    }
    if (b.parent >= static_cast<int>(i)) fail(who + ": parent is not before the body");  // by construction
    m.body_names[i] = b.name;
    m.joint_names[i] = b.joint;
    m.parent[i] = b.parent;
    m.joint_type[i] = b.type;
    m.q_index[i] = nq;
    m.v_index[i] = nv;
    const int jnv = b.type == JointType::kFree ? 6 : 1;
    m.joint_nv[i] = jnv;
    nq += b.type == JointType::kFree ? 7 : 1;
    nv += jnv;
    m.R_PJ[i] = b.X_PJ.R;
    m.p_PJ[i] = b.X_PJ.p;
    m.axis[i] = b.axis;
    const Eigen::Matrix3d K = skew(b.axis);
    m.K1[i] = b.X_PJ.R * K;
    m.K2[i] = b.X_PJ.R * K * K;
    m.mass[i] = b.inertia.mass;
    m.com[i] = b.inertia.com;
    m.I_com[i] = 0.5 * (b.inertia.I_com + b.inertia.I_com.transpose());
    m.total_mass += b.inertia.mass;
  }
  m.nq = nq;
  m.nv = nv;
  m.dof_parent.resize(static_cast<std::size_t>(nv));
  m.dof_body.resize(static_cast<std::size_t>(nv));
  for (std::size_t i = 0; i < nb; ++i) {
    const int k0 = m.v_index[i];
    const int p = m.parent[i];
    for (int j = 0; j < m.joint_nv[i]; ++j) {
      const auto k = static_cast<std::size_t>(k0 + j);
      m.dof_body[k] = static_cast<int>(i);
      if (j > 0) {
        m.dof_parent[k] = k0 + j - 1;
      } else {
        const auto pp = static_cast<std::size_t>(p);
        m.dof_parent[k] = p < 0 ? -1 : m.v_index[pp] + m.joint_nv[pp] - 1;
      }
    }
  }
  m.dof_path_offset.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int k = 0; k < nv; ++k) {
    for (int j = m.dof_parent[static_cast<std::size_t>(k)]; j >= 0; j = m.dof_parent[static_cast<std::size_t>(j)]) {
      m.dof_path.push_back(j);
    }
    m.dof_path_offset[static_cast<std::size_t>(k) + 1] = static_cast<int>(m.dof_path.size());
  }
  std::set<std::string> names;
  for (const auto& f : frames_) {
    if (!names.insert(f.name).second) fail("frame name '" + f.name + "' used twice");
  }
  m.frames = frames_;
  return m;
}

}  // namespace legd::dynamics
