// Who may command (issue 14): the daemon's LCM receive socket takes datagrams from this
// host only (lcm.remote_commands: false). Inside a private network namespace
// (tools/netns-run) a second address on lo, 10.9.9.9, stands for another host: a datagram
// sent from it is what a LAN host's would be at the socket (a source outside 127.0.0.0/8).
// The same datagram reaches a socket without the filter, so the test's premise is checked.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "legd/daemon/app/lcm_bridge.hpp"
#include "legd/lcm/defaults.hpp"

namespace legd::daemon {
namespace {

struct Counter {
  int n = 0;
  void handle(const lcm::ReceiveBuffer*, const std::string&) { ++n; }
};

// One LCM small message (udpm "LC02": magic, sequence number, channel, payload) from `src`.
void send_from(const char* src, const std::string& channel, std::uint32_t seq) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ASSERT_EQ(::inet_pton(AF_INET, src, &a.sin_addr), 1);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << std::strerror(errno);
  in_addr ifaddr = a.sin_addr;
  ASSERT_EQ(::setsockopt(s, IPPROTO_IP, IP_MULTICAST_IF, &ifaddr, sizeof ifaddr), 0);
  std::vector<std::uint8_t> msg = {0x4c, 0x43, 0x30, 0x32};
  for (int i = 3; i >= 0; --i) msg.push_back(static_cast<std::uint8_t>(seq >> (8 * i)));
  msg.insert(msg.end(), channel.begin(), channel.end());
  msg.push_back(0);
  msg.insert(msg.end(), {1, 2, 3, 4});
  sockaddr_in g{};
  g.sin_family = AF_INET;
  g.sin_port = htons(legd::msgs::kMulticastPort);
  ASSERT_EQ(::inet_pton(AF_INET, legd::msgs::kMulticastGroup, &g.sin_addr), 1);
  ASSERT_EQ(::sendto(s, msg.data(), msg.size(), 0, reinterpret_cast<sockaddr*>(&g), sizeof g),
            static_cast<ssize_t>(msg.size()))
      << std::strerror(errno);
  ::close(s);
}

void pump(lcm::LCM& a, lcm::LCM& b) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  while (std::chrono::steady_clock::now() < end) {
    a.handleTimeout(10);
    b.handleTimeout(10);
  }
}

TEST(LcmSources, OnlyThisHostReachesTheDaemonsSocket) {
  ASSERT_EQ(std::system("ip addr add 10.9.9.9/32 dev lo"), 0) << "needs a private network namespace";
  lcm::LCM open(legd::msgs::kUrl);
  ASSERT_TRUE(open.good());
  (void)open.getFileno();  // its receive socket first, so it is not the one restricted
  lcm::LCM filtered(legd::msgs::kUrl);
  ASSERT_TRUE(filtered.good());
  EXPECT_EQ(restrict_lcm_to_this_host(filtered, legd::msgs::kMulticastPort), 1);
  Counter in_filtered, in_open;
  filtered.subscribe("LEGD_MODE", &Counter::handle, &in_filtered);
  open.subscribe("LEGD_MODE", &Counter::handle, &in_open);

  send_from("10.9.9.9", "LEGD_MODE", 1);  // "another host"
  pump(filtered, open);
  EXPECT_EQ(in_open.n, 1) << "the datagram did not arrive at all: the test proves nothing";
  EXPECT_EQ(in_filtered.n, 0) << "a datagram from outside 127.0.0.0/8 reached the daemon's socket";

  send_from("127.0.0.1", "LEGD_MODE", 2);  // this host
  pump(filtered, open);
  EXPECT_EQ(in_open.n, 2);
  EXPECT_EQ(in_filtered.n, 1);
}

}  // namespace
}  // namespace legd::daemon
