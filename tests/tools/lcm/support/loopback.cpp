// The loopback-only guard (loopback.hpp).

#include "loopback.hpp"

#include <gtest/gtest.h>

#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

namespace legd::lcm_tools::testing {

void require_loopback_only() {
  std::vector<std::string> names;
  if (struct if_nameindex* list = if_nameindex()) {
    for (const struct if_nameindex* entry = list; entry->if_index != 0; ++entry) {
      names.emplace_back(entry->if_name);
    }
    if_freenameindex(list);
  }
  ASSERT_EQ(names, std::vector<std::string>{"lo"})
      << "not publishing: interfaces besides lo exist here. Run through tools/netns-run "
         "(ctest does), which makes a namespace with lo alone.";
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  ifreq request{};
  std::strncpy(request.ifr_name, "lo", IFNAMSIZ - 1);
  const int got = ioctl(fd, SIOCGIFFLAGS, &request);
  close(fd);
  ASSERT_EQ(got, 0) << "cannot read the flags of lo";
  EXPECT_TRUE(request.ifr_flags & IFF_UP) << "lo is down";
  EXPECT_TRUE(request.ifr_flags & IFF_MULTICAST) << "lo has multicast off";
}

}  // namespace legd::lcm_tools::testing
