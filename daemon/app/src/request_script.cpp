#include "legd/daemon/app/request_script.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace legd::daemon {
namespace {

constexpr std::array<const char*, 7> kModes = {"idle", "damping", "stand_up", "control",
                                               "sit_down", "estop", "clear_estop"};

}  // namespace

RequestScript RequestScript::load(const std::filesystem::path& file, std::uint64_t repeat_every) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the request script");
  struct Entry {
    std::uint64_t tick;
    std::size_t order;
    IntakeRequest r;
  };
  std::vector<Entry> entries;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto fail = [&](const std::string& why) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": " + why);
    };
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string when, mode;
    if (!(words >> when)) continue;  // blank or comment
    if (!(words >> mode)) fail("expected '<tick>[-<tick>] <mode> [vx vy yaw_rate]'");
    std::uint64_t from = 0, to = 0;
    try {
      const auto dash = when.find('-');
      std::size_t used = 0;
      from = std::stoull(when.substr(0, dash), &used);
      if (used != (dash == std::string::npos ? when.size() : dash)) throw std::invalid_argument(when);
      to = dash == std::string::npos ? from : std::stoull(when.substr(dash + 1));
    } catch (const std::exception&) {
      fail("'" + when + "' is not a tick or a tick range (e.g. 1600-5600)");
    }
    if (to < from) fail("tick range " + when + " ends before it starts");
    const auto it = std::find(kModes.begin(), kModes.end(), mode);
    if (it == kModes.end()) fail("unknown mode '" + mode + "' (idle, damping, stand_up, control, sit_down, estop, clear_estop)");
    IntakeRequest r;
    r.kind = IntakeKind::kMode;
    r.mode = static_cast<std::uint8_t>(it - kModes.begin());
    r.request_id = number;  // the line: events quote it
    std::array<double, 3> v{};
    std::size_t given = 0;
    for (double& x : v) {
      if (words >> x) ++given;
    }
    std::string rest;
    if (words.fail() && !words.eof()) fail("velocities must be numbers");
    if (words >> rest) fail("unexpected '" + rest + "'");
    if (given != 0 && (given != 3 || mode != "control")) fail("only control takes velocities: vx vy yaw_rate");
    for (double x : v) {
      if (!std::isfinite(x) || std::abs(x) > 2.0) fail("velocity out of range [-2, 2]");
    }
    r.vx = v[0];
    r.vy = v[1];
    r.yaw_rate = v[2];
    for (std::uint64_t t = from; t <= to; t += std::max<std::uint64_t>(repeat_every, 1)) {
      entries.push_back({t, entries.size(), r});
      if (from == to) break;
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.tick < b.tick; });
  RequestScript s;
  for (const Entry& e : entries) {
    s.ticks_.push_back(e.tick);
    s.requests_.push_back(e.r);
  }
  return s;
}

std::span<const IntakeRequest> RequestScript::requests_at(std::uint64_t tick) noexcept {
  while (next_ < ticks_.size() && ticks_[next_] < tick) ++next_;  // ticks skipped by the loop
  const std::size_t first = next_;
  while (next_ < ticks_.size() && ticks_[next_] == tick) ++next_;
  return {requests_.data() + first, next_ - first};
}

}  // namespace legd::daemon
