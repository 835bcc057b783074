// Who may command (issue 14): the daemon's LCM receive socket takes datagrams from this
// host only (lcm.remote_commands: false). Inside a private network namespace
// (tools/netns-run) a second namespace, "another host", is joined to ours by a veth pair
// (10.9.0.2 -> 10.9.0.1): its unicast datagrams to the LCM port are what a LAN host's
// would be. A plain socket on another port receives the same datagrams, so the path is
// shown to work and the filter is what stops them. A local sender (to the group routed on
// lo, source 0.0.0.0 here as in user-mode Linux) is heard.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "legd/daemon/app/lcm_bridge.hpp"
#include "legd/lcm/defaults.hpp"

namespace legd::daemon {
namespace {

struct Counter {
  int n = 0;
  void handle(const lcm::ReceiveBuffer*, const std::string&) { ++n; }
};

// One LCM small message ("LC02": magic, sequence number, channel NUL, payload) as bash
// prints it, for /dev/udp.
std::string lcm_datagram_printf(const char* channel) {
  return std::string("printf 'LC02\\000\\000\\000\\001") + channel + "\\000abcd'";
}

void pump(lcm::LCM& l, int ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  while (std::chrono::steady_clock::now() < end) l.handleTimeout(10);
}

class LcmSources : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* setup =
        "ip netns add legd-remote && ip link add v0 type veth peer name v1 && "
        "ip link set v1 netns legd-remote && ip addr add 10.9.0.1/24 dev v0 && ip link set v0 up && "
        "ip -n legd-remote addr add 10.9.0.2/24 dev v1 && ip -n legd-remote link set v1 up && "
        "ip -n legd-remote link set lo up";
    ASSERT_EQ(std::system(setup), 0) << "needs root in a private network namespace (tools/netns-run)";
  }
  void TearDown() override { (void)std::system("ip netns del legd-remote 2>/dev/null; ip link del v0 2>/dev/null"); }
  static int remote_send(int port) {
    const std::string cmd = "ip netns exec legd-remote bash -c \"" + lcm_datagram_printf("LEGD_MODE") +
                            " > /dev/udp/10.9.0.1/" + std::to_string(port) + "\"";
    return std::system(cmd.c_str());
  }
};

TEST_F(LcmSources, OnlyThisHostReachesTheDaemonsSocket) {
  lcm::LCM filtered(legd::msgs::kUrl);
  ASSERT_TRUE(filtered.good());
  EXPECT_EQ(restrict_lcm_to_this_host(filtered, legd::msgs::kMulticastPort), 1);
  Counter heard;
  filtered.subscribe("LEGD_MODE", &Counter::handle, &heard);

  // The premise: a datagram from the other namespace reaches this one (a plain socket).
  const int plain = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(7668);
  ASSERT_EQ(::bind(plain, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(remote_send(7668), 0);
  pollfd p{plain, POLLIN, 0};
  EXPECT_EQ(::poll(&p, 1, 2000), 1) << "the path from the other namespace does not work: the test proves nothing";
  ::close(plain);

  // From "another host" to the LCM port: dropped.
  ASSERT_EQ(remote_send(legd::msgs::kMulticastPort), 0);
  pump(filtered, 300);
  EXPECT_EQ(heard.n, 0) << "a datagram from another host reached the daemon's socket";

  // From this host, as the tools send: heard.
  lcm::LCM local(legd::msgs::kUrl);
  const std::uint8_t payload[4] = {1, 2, 3, 4};
  ASSERT_EQ(local.publish("LEGD_MODE", payload, sizeof payload), 0);
  pump(filtered, 300);
  EXPECT_EQ(heard.n, 1);
}

}  // namespace
}  // namespace legd::daemon
