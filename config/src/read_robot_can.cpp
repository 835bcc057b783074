#include "sections.hpp"

#include <algorithm>
#include <map>
#include <set>

namespace legd::config::detail {
namespace {

namespace fs = std::filesystem;

// ---- can -------------------------------------------------------------------------------

bool valid_interface_name(const std::string& s) {
  // Linux's dev_valid_name: 1..15 characters, not "." or "..", no '/', ':' or spaces.
  if (s.empty() || s.size() > 15 || s == "." || s == "..") {
    return false;
  }
  return std::none_of(s.begin(), s.end(), [](char c) {
    return c == '/' || c == ':' || c == ' ' || c == '\t' || c == '\n';
  });
}

CanBus read_bus(const std::string& name, const Value& v) {
  CanBus bus;
  bus.name = name;
  v.read_map([&](MapReader& m) {
    bus.interface = name;
    if (auto i = m.optional("interface")) {
      bus.interface = i->as_string();
      if (!valid_interface_name(bus.interface)) {
        i->fail("'" + bus.interface + "' is not a valid network interface name");
      }
    } else if (!valid_interface_name(name)) {
      v.fail("bus name '" + name +
             "' is not a valid network interface name: give `interface` explicitly");
    }
    bus.fd = m.required("fd").as_bool();
    bus.nominal_bitrate =
        static_cast<std::uint32_t>(m.required("nominal_bitrate").as_int(10'000, 1'000'000));
    if (bus.fd) {
      bus.data_bitrate = static_cast<std::uint32_t>(
          m.required("data_bitrate").as_int(bus.nominal_bitrate, 8'000'000));
    } else {
      if (auto d = m.optional("data_bitrate")) {
        d->fail("a data bitrate applies only to CAN FD buses (this bus has fd: false)");
      }
      bus.data_bitrate = bus.nominal_bitrate;
    }
  });
  return bus;
}

// Reads {bus: <name>, node_id: <id>} and claims the id on its bus.
CanNode read_node(const Value& v, const std::string& who, const CanConfig& can,
                  std::vector<std::map<int, std::string>>& used) {
  CanNode node;
  v.read_map([&](MapReader& m) {
    const Value bus = m.required("bus");
    const std::string bus_name = bus.as_string();
    const auto it = std::find_if(can.buses.begin(), can.buses.end(),
                                 [&](const CanBus& b) { return b.name == bus_name; });
    if (it == can.buses.end()) {
      bus.fail("bus '" + bus_name + "' is not defined in can.buses");
    }
    node.bus = static_cast<std::size_t>(it - can.buses.begin());
    const Value id = m.required("node_id");
    node.node_id = static_cast<std::uint8_t>(id.as_int(1, 127));
    auto [slot, fresh] = used[node.bus].emplace(node.node_id, who);
    if (!fresh) {
      id.fail("node id " + std::to_string(node.node_id) + " is already used on bus '" +
              bus_name + "' by " + slot->second);
    }
  });
  return node;
}

}  // namespace

// A relative path in the YAML file is relative to the file's directory.
fs::path resolve(const fs::path& dir, const fs::path& p) {
  return p.is_absolute() ? p : (dir / p).lexically_normal();
}

// ---- robot -----------------------------------------------------------------------------

void read_robot(const Value& v, const fs::path& dir, Config& cfg, Sources& src,
                std::optional<Value>& urdf_key) {
  v.read_map([&](MapReader& m) {
    urdf_key = m.required("urdf");
    cfg.robot.urdf = resolve(dir, urdf_key->as_string());
    const Value order = m.required("joint_order");
    if (order.list_size() == 0) {
      order.fail("must list at least one joint");
    }
    order.read_list([&](const Value& item) {
      const std::string name = item.as_string();
      if (const auto first = cfg.joint_index(name)) {
        item.fail("joint '" + name + "' is listed twice (first as " +
                  src.joint_order[*first].path() + ")");
      }
      cfg.robot.joint_order.push_back(name);
      src.joint_order.push_back(item);
    });
  });
}

void read_can(const Value& v, Config& cfg) {
  CanConfig& can = cfg.can;
  v.read_map([&](MapReader& m) {
    const Value buses = m.required("buses");
    buses.read_map([&](MapReader& bm) {
      std::set<std::string> interfaces;
      for (const auto& e : bm.entries()) {
        can.buses.push_back(read_bus(e.name, e.value));
        if (!interfaces.insert(can.buses.back().interface).second) {
          e.value.fail("interface '" + can.buses.back().interface +
                       "' is already used by another bus");
        }
      }
      if (can.buses.empty()) {
        bm.fail("must define at least one bus");
      }
    });

    std::vector<std::map<int, std::string>> used(can.buses.size());
    const std::size_t n = cfg.num_joints();
    std::vector<std::optional<CanNode>> joints(n);
    const Value joints_value = m.required("joints");
    joints_value.read_map([&](MapReader& jm) {
      for (const auto& e : jm.entries()) {
        const auto index = cfg.joint_index(e.name);
        if (!index) {
          e.key.fail("joint '" + e.name + "' is not in robot.joint_order");
        }
        joints[*index] = read_node(e.value, "joint " + e.name, can, used);
      }
    });
    for (std::size_t i = 0; i < n; ++i) {
      if (!joints[i]) {
        joints_value.fail("no entry for joint '" + cfg.robot.joint_order[i] + "'");
      }
      can.joints.push_back(*joints[i]);
      can.buses[joints[i]->bus].joints.push_back(i);
    }

    can.imu = read_node(m.required("imu"), "the IMU", can, used);
    can.buses[can.imu.bus].has_imu = true;
  });
}

}  // namespace legd::config::detail
