// Every legd_msgs type through real LCM udpm, default URL, from one lcm::LCM instance to
// another. Runs only inside tools/netns-run's private network namespace: each test first
// checks that the only network interface is `lo`, and fails without publishing
// anything if not, so test traffic can never leave the machine.

#include "sample_messages.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>

#include <lcm/lcm-cpp.hpp>

#include <gtest/gtest.h>

#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using legd::testing::encode;
using legd::testing::expect_same;
using legd::testing::MessageTraits;
using Clock = std::chrono::steady_clock;

constexpr auto kReceiveTimeout = std::chrono::seconds(3);
constexpr auto kRepublishInterval = std::chrono::milliseconds(500);
constexpr std::size_t kDatagramPayload = 1400;  // LCM udpm fragments above this

/// Names of every network interface in this network namespace (netlink, so it sees this
/// namespace whatever /sys shows).
std::vector<std::string> interface_names() {
  std::vector<std::string> names;
  if (struct if_nameindex* list = if_nameindex()) {
    for (auto* i = list; i->if_index != 0; ++i) names.emplace_back(i->if_name);
    if_freenameindex(list);
  }
  return names;
}

/// Flags of interface `name`, or nullopt if it cannot be queried.
std::optional<short> interface_flags(const char* name) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::nullopt;
  ifreq request{};
  std::strncpy(request.ifr_name, name, IFNAMSIZ - 1);
  const int result = ioctl(fd, SIOCGIFFLAGS, &request);
  close(fd);
  if (result != 0) return std::nullopt;
  return request.ifr_flags;
}

void require_loopback_only() {
  const auto names = interface_names();
  ASSERT_EQ(names, std::vector<std::string>{"lo"})
      << "refusing to publish: this network namespace has interfaces besides lo. Run "
         "this test through tools/netns-run (ctest does), which gives it a private "
         "namespace with only lo.";
  const auto flags = interface_flags("lo");
  ASSERT_TRUE(flags.has_value()) << "cannot read the flags of lo";
  ASSERT_TRUE(*flags & IFF_UP) << "lo is down (tools/netns-run brings it up)";
  ASSERT_TRUE(*flags & IFF_MULTICAST) << "lo has multicast off (tools/netns-run turns it on)";
}

/// What arrived on one channel: the first message's bytes.
struct Inbox {
  std::optional<std::vector<std::uint8_t>> bytes;
  int messages = 0;
  void on_message(const lcm::ReceiveBuffer* buffer, const std::string& /*channel*/) {
    ++messages;
    if (!bytes) {
      const auto* data = static_cast<const std::uint8_t*>(buffer->data);
      bytes.emplace(data, data + buffer->data_size);
    }
  }
};

class LcmRoundTrip : public ::testing::Test {
 protected:
  static constexpr const char* kHint =
      " (no multicast route on lo? tools/netns-run adds 239.255.76.0/24 dev lo)";

  void SetUp() override {
    // Before any LCM instance exists: nothing may be sent unless the check passes.
    ASSERT_NO_FATAL_FAILURE(require_loopback_only());
    publisher_ = std::make_unique<lcm::LCM>(legd::msgs::kUrl);
    subscriber_ = std::make_unique<lcm::LCM>(legd::msgs::kUrl);
    ASSERT_TRUE(publisher_->good()) << "publisher: cannot open " << legd::msgs::kUrl << kHint;
    ASSERT_TRUE(subscriber_->good()) << "subscriber: cannot open " << legd::msgs::kUrl << kHint;
  }

  /// Publishes `message` on `channel` and waits (bounded) for the subscriber to get it;
  /// republishes every kRepublishInterval in case a datagram was lost. Returns the
  /// received bytes, or nullopt on timeout.
  template <class Message>
  std::optional<std::vector<std::uint8_t>> send_and_receive(const std::string& channel,
                                                            const Message& message) {
    Inbox inbox;
    // Subscribing opens and joins the receive socket, so it precedes publishing.
    lcm::Subscription* subscription = subscriber_->subscribe(channel, &Inbox::on_message, &inbox);
    EXPECT_NE(subscription, nullptr);
    const auto deadline = Clock::now() + kReceiveTimeout;
    auto next_publish = Clock::now();
    while (!inbox.bytes && Clock::now() < deadline) {
      if (Clock::now() >= next_publish) {
        EXPECT_EQ(publisher_->publish(channel, &message), 0) << "publish on " << channel;
        next_publish = Clock::now() + kRepublishInterval;
      }
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::min(next_publish, deadline) - Clock::now());
      const int wait_ms = static_cast<int>(std::max<std::int64_t>(wait.count(), 1));
      const int handled = subscriber_->handleTimeout(wait_ms);
      EXPECT_GE(handled, 0) << "handleTimeout failed";
      if (handled < 0) break;
    }
    subscriber_->unsubscribe(subscription);
    return inbox.bytes;
  }

  /// The whole check for one message: bytes on the wire as encoded, every field back.
  template <class Message>
  void expect_round_trip(const std::string& channel, const Message& sent) {
    const auto received = send_and_receive(channel, sent);
    ASSERT_TRUE(received.has_value())
        << Message::getTypeName() << " not received on " << channel << " within "
        << std::chrono::duration_cast<std::chrono::milliseconds>(kReceiveTimeout).count()
        << " ms";
    EXPECT_EQ(*received, encode(sent));
    Message decoded{};
    ASSERT_TRUE(legd::msgs::try_decode(received->data(), received->size(), decoded));
    expect_same(sent, decoded);
  }

  std::unique_ptr<lcm::LCM> publisher_;
  std::unique_ptr<lcm::LCM> subscriber_;
};

template <class Message>
class LcmRoundTripOf : public LcmRoundTrip {};
TYPED_TEST_SUITE(LcmRoundTripOf, legd::testing::AllMessageTypes, legd::testing::MessageTypeName);

TYPED_TEST(LcmRoundTripOf, EveryFieldArrives) {
  this->expect_round_trip(MessageTraits<TypeParam>::kChannel, MessageTraits<TypeParam>::sample());
}

// A parameter list far bigger than one datagram: LCM fragments it and reassembles it.
TEST_F(LcmRoundTrip, FragmentedParamListArrivesWhole) {
  const auto list = legd::testing::sample_param_list(300);
  ASSERT_GT(static_cast<std::size_t>(list.getEncodedSize()), 10 * kDatagramPayload);
  expect_round_trip(legd::msgs::channel::kParamList, list);
}

// A robot state with more joints than ANYmal's 12 and just over one datagram.
TEST_F(LcmRoundTrip, RobotStateOfAnyJointCountArrives) {
  const auto state = legd::testing::sample_robot_state(40);
  ASSERT_GT(static_cast<std::size_t>(state.getEncodedSize()), kDatagramPayload);
  expect_round_trip(legd::msgs::channel::kState, state);
}

// A subscriber gets only its channel: a message on another channel is not delivered.
TEST_F(LcmRoundTrip, OtherChannelsAreNotDelivered) {
  Inbox state_inbox;
  lcm::Subscription* subscription =
      subscriber_->subscribe(legd::msgs::channel::kState, &Inbox::on_message, &state_inbox);
  // The event arrives (so the subscriber is receiving), the state inbox stays empty.
  expect_round_trip(legd::msgs::channel::kEvent, legd::testing::sample_event());
  subscriber_->handleTimeout(50);
  EXPECT_EQ(state_inbox.messages, 0);
  subscriber_->unsubscribe(subscription);
}

}  // namespace
