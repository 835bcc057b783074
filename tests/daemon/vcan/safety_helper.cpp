// legd-test-safety-helper: what tests/daemon/vcan/safety_test.sh needs around the daemon,
// as one small binary (a process start inside user-mode Linux costs seconds, python3's
// minutes):
//   legd-test-safety-helper notify SOCKET FILE   a fake systemd: binds the datagram socket
//       SOCKET (NOTIFY_SOCKET) and writes the running count of WATCHDOG=1 into FILE
//   legd-test-safety-helper flood SECONDS        LCM datagrams on LEGD_MODE whose payload
//       is no mode_command_t, for SECONDS; prints how many
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "legd/lcm/defaults.hpp"

namespace {

int notify(const char* path, const char* file) {
  const int s = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path, sizeof a.sun_path - 1);
  ::unlink(path);
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    std::perror("bind");
    return 1;
  }
  long n = 0;
  char buf[4096];
  for (;;) {
    const ssize_t got = ::recv(s, buf, sizeof buf - 1, 0);
    if (got <= 0) continue;
    buf[got] = '\0';
    if (std::strstr(buf, "WATCHDOG=1") == nullptr) continue;
    ++n;
    const std::string tmp = std::string(file) + ".tmp";
    if (FILE* f = std::fopen(tmp.c_str(), "w")) {
      std::fprintf(f, "%ld\n", n);
      std::fclose(f);
      std::rename(tmp.c_str(), file);
    }
  }
}

int flood(double seconds) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int ttl = 0;
  ::setsockopt(s, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
  sockaddr_in g{};
  g.sin_family = AF_INET;
  g.sin_port = htons(legd::msgs::kMulticastPort);
  ::inet_pton(AF_INET, legd::msgs::kMulticastGroup, &g.sin_addr);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  unsigned seq = 0;
  unsigned char msg[64] = {'L', 'C', '0', '2'};
  while (std::chrono::steady_clock::now() < end) {
    ++seq;
    for (int i = 0; i < 4; ++i) msg[4 + i] = static_cast<unsigned char>(seq >> (24 - 8 * i));
    std::memcpy(msg + 8, "LEGD_MODE", 10);
    for (int i = 18; i < 50; ++i) msg[i] = static_cast<unsigned char>(seq * 31u + static_cast<unsigned>(i));
    (void)::sendto(s, msg, 50, 0, reinterpret_cast<sockaddr*>(&g), sizeof g);
    if (seq % 50 == 0) ::usleep(10'000);
  }
  std::printf("%u\n", seq);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "notify") == 0) return notify(argv[2], argv[3]);
  if (argc == 3 && std::strcmp(argv[1], "flood") == 0) return flood(std::atof(argv[2]));
  std::fprintf(stderr, "usage: legd-test-safety-helper notify SOCKET FILE | flood SECONDS\n");
  return 2;
}
