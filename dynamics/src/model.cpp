#include "legd/dynamics/model.hpp"

#include <stdexcept>
#include <string>

namespace legd::dynamics {

namespace {

template <typename Names>
int find_name(const Names& names, std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int Model::frame_id(std::string_view name) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == name) return static_cast<int>(i);
  }
  throw std::invalid_argument("legd::dynamics::Model: no frame named '" + std::string(name) + "'");
}

int Model::body_id(std::string_view name) const {
  const int i = find_name(body_names, name);
  if (i < 0) {
    throw std::invalid_argument("legd::dynamics::Model: no body named '" + std::string(name) + "'");
  }
  return i;
}

int Model::joint_v_index(std::string_view name) const {
  const int i = find_name(joint_names, name);
  if (i < 0 || joint_type[static_cast<std::size_t>(i)] != JointType::kRevolute) {
    throw std::invalid_argument("legd::dynamics::Model: no revolute joint named '" +
                                std::string(name) + "'");
  }
  return v_index[static_cast<std::size_t>(i)];
}

int Model::joint_q_index(std::string_view name) const {
  const int i = find_name(joint_names, name);
  if (i < 0 || joint_type[static_cast<std::size_t>(i)] != JointType::kRevolute) {
    throw std::invalid_argument("legd::dynamics::Model: no revolute joint named '" +
                                std::string(name) + "'");
  }
  return q_index[static_cast<std::size_t>(i)];
}

}  // namespace legd::dynamics
