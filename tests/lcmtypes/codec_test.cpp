// Host-side tests of the legd_msgs types and legd/lcm/defaults.hpp: encode/decode of
// every type in memory (no sockets, no LCM instance), and the default URL.

#include "sample_messages.hpp"

#include <legd/lcm/decode.hpp>
#include <legd/lcm/defaults.hpp>
#include <legd_msgs/mode_command_t.hpp>
#include <legd/testing/alloc_counter.hpp>
#include <legd/testing/paths.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <string_view>

namespace {

using legd::testing::encode;
using legd::testing::expect_same;
using legd::testing::MessageTraits;
namespace defaults = legd::msgs;

template <class Message>
class Codec : public ::testing::Test {};
TYPED_TEST_SUITE(Codec, legd::testing::AllMessageTypes, legd::testing::MessageTypeName);

TYPED_TEST(Codec, DecodeOfEncodeGivesEveryFieldBack) {
  const TypeParam sent = MessageTraits<TypeParam>::sample();
  const auto bytes = encode(sent);
  // The 8-byte fingerprint and at least a utime.
  ASSERT_GE(bytes.size(), 16u);

  TypeParam received{};  // all zero: the samples have no zero fields to hide behind
  ASSERT_EQ(received.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  expect_same(sent, received);
  // Catches a field the comparison above might have forgotten: the wire format holds
  // every field, so equal bytes mean equal messages.
  EXPECT_EQ(encode(received), bytes);
}

TYPED_TEST(Codec, DecodeRefusesATruncatedBuffer) {
  const auto bytes = encode(MessageTraits<TypeParam>::sample());
  for (const std::size_t cut : {std::size_t{1}, std::size_t{7}, bytes.size() / 2}) {
    TypeParam received{};
    EXPECT_LT(received.decode(bytes.data(), 0, static_cast<int>(bytes.size() - cut)), 0)
        << "cut " << cut << " of " << bytes.size() << " bytes";
  }
}

TYPED_TEST(Codec, DecodeRefusesAWrongFingerprint) {
  auto bytes = encode(MessageTraits<TypeParam>::sample());
  bytes[3] ^= 0x40;
  TypeParam received{};
  EXPECT_LT(received.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
}

TYPED_TEST(Codec, TryDecodeAcceptsExactlyOneWholeMessage) {
  const TypeParam sent = MessageTraits<TypeParam>::sample();
  auto bytes = encode(sent);
  TypeParam received{};
  ASSERT_TRUE(legd::msgs::try_decode(bytes.data(), bytes.size(), received));
  expect_same(sent, received);

  TypeParam truncated{};
  EXPECT_FALSE(legd::msgs::try_decode(bytes.data(), bytes.size() - 1, truncated));
  bytes.push_back(0);  // one byte too many: not exactly one message
  TypeParam padded{};
  EXPECT_FALSE(legd::msgs::try_decode(bytes.data(), bytes.size(), padded));
  EXPECT_FALSE(legd::msgs::try_decode(nullptr, 0, padded));
}

// A string length field of 0 or below makes lcm-gen 1.3.1's decode throw; try_decode
// must report it as a bad message instead (the daemon decodes tools' requests with it).
TEST(Codec, TryDecodeSurvivesAMalformedStringLength) {
  const auto good = encode(legd::testing::sample_param_set());
  // param_set_t: fingerprint (8), utime (8), request_id (8), then name's int32 length.
  constexpr std::size_t kNameLength = 24;
  for (const std::uint32_t length : {0u, 0xfffffffbu /* -5 */, 0x7fffffffu}) {
    auto bad = good;
    bad[kNameLength + 0] = static_cast<std::uint8_t>(length >> 24);
    bad[kNameLength + 1] = static_cast<std::uint8_t>(length >> 16);
    bad[kNameLength + 2] = static_cast<std::uint8_t>(length >> 8);
    bad[kNameLength + 3] = static_cast<std::uint8_t>(length);
    legd_msgs::param_set_t received{};
    EXPECT_FALSE(legd::msgs::try_decode(bad.data(), bad.size(), received)) << "length " << length;
  }
}

// The generated decode itself refuses them (lcmtypes/run_lcm_gen.cmake hardens it):
// returns -1, throws nothing, allocates nothing huge. INT_MIN is the length the fuzzer
// found (lcm-gen's `length - 1` overflowed; UBSan stopped there).
TEST(Codec, DecodeRefusesBadStringLengthsWithoutThrowing) {
  const auto good = encode(legd::testing::sample_param_set());
  constexpr std::size_t kNameLength = 24;
  for (const std::uint32_t length : {0u, 0xffffffffu, 0xfffffffbu, 0x80000000u /* INT_MIN */, 0x7fffffffu}) {
    auto bad = good;
    for (int i = 0; i < 4; ++i) bad[kNameLength + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(length >> (24 - 8 * i));
    legd_msgs::param_set_t received{};
    int result = 0;
    EXPECT_NO_THROW(result = received.decode(bad.data(), 0, static_cast<int>(bad.size()))) << "length " << length;
    EXPECT_EQ(result, -1) << "length " << length;
  }
}

// A string with a NUL inside is no message encode() writes (it writes strlen + 1 bytes):
// refused, so that nothing decoded can be echoed into a reply that encodes short (found by
// fuzz_lcm_intake: the refusal of such a param_set_t published an ack with unwritten bytes).
TEST(Codec, DecodeRefusesANulInsideAString) {
  const auto good = encode(legd::testing::sample_param_set());
  constexpr std::size_t kNameBytes = 28;  // after the name's int32 length
  ASSERT_GT(legd::testing::sample_param_set().name.size(), 2u);
  auto bad = good;
  bad[kNameBytes + 1] = 0;
  legd_msgs::param_set_t received{};
  EXPECT_EQ(received.decode(bad.data(), 0, static_cast<int>(bad.size())), -1);
  EXPECT_FALSE(legd::msgs::try_decode(bad.data(), bad.size(), received));
  EXPECT_GT(received.decode(good.data(), 0, static_cast<int>(good.size())), 0);
}

// An array count that is negative, larger than the bytes left, or so large that
// count * element size wraps an int (2^29 doubles = 2^32 bytes) is refused before any
// std::vector is sized by it.
TEST(Codec, DecodeRefusesBadArrayCountsWithoutAllocating) {
  const auto state = encode(legd::testing::sample_robot_state(12));
  const auto list = encode(legd::testing::sample_param_list(3));
  // robot_state_t: fingerprint 8, utime 8, tick 8, daemon_mode 1, then num_joints.
  // param_list_t: fingerprint 8, utime 8, then num_params.
  for (const std::uint32_t count : {0xffffffffu, 0x80000000u, 0x20000000u, 0x10000000u, 0x7fffffffu, 13u}) {
    auto bad_state = state;
    auto bad_list = list;
    for (int i = 0; i < 4; ++i) {
      const auto byte = static_cast<std::uint8_t>(count >> (24 - 8 * i));
      bad_state[25 + static_cast<std::size_t>(i)] = byte;
      bad_list[16 + static_cast<std::size_t>(i)] = byte;
    }
    legd::testing::AllocationCounter allocations;
    legd_msgs::robot_state_t s{};
    legd_msgs::param_list_t l{};
    int rs = 0, rl = 0;
    EXPECT_NO_THROW(rs = s.decode(bad_state.data(), 0, static_cast<int>(bad_state.size()))) << count;
    EXPECT_NO_THROW(rl = l.decode(bad_list.data(), 0, static_cast<int>(bad_list.size()))) << count;
    EXPECT_LT(rs, 0) << "num_joints " << count;
    EXPECT_LT(rl, 0) << "num_params " << count;
    if (count != 13u) {
      EXPECT_EQ(allocations.allocations(), 0u) << "count " << count;
    }
  }
}

// Fingerprints are what stops one type being decoded as another.
template <class... Ts>
std::vector<std::int64_t> hashes(::testing::Types<Ts...> /*types*/) {
  return {Ts::getHash()...};
}

// lcm-gen 1.3.1 decodes a double through an int64_t* to it (lcm_coretypes.h,
// __double_decode_array): under -O2/-O3 strict aliasing lets GCC 12 read the double
// before the store and get 0. Seen in legd-plot: every vx of a logged mode_command_t
// came out 0 while the bytes held 0.2. legd::lcmtypes compiles its users with
// -fno-strict-aliasing; this decodes the same bytes into a local, as that code did.
const unsigned char kWalkBytes[] = {0x5f, 0x2d, 0x64, 0x67, 0x35, 0x78, 0x23, 0xa0,   // fingerprint
                                    0, 0, 0, 0, 0x3b, 0xb1, 0xad, 0xc4,               // utime
                                    0, 0, 0, 0, 0, 0, 0, 0,                           // request_id
                                    3,                                                // requested_mode
                                    0x3f, 0xc9, 0x99, 0x99, 0x99, 0x99, 0x99, 0x9a,   // vx 0.2
                                    0xbf, 0xb9, 0x99, 0x99, 0x99, 0x99, 0x99, 0x9a,   // vy -0.1
                                    0x40, 0x09, 0x21, 0xfb, 0x54, 0x44, 0x2d, 0x18};  // yaw_rate pi

// A field of a message decoded into a local and returned at once: the shape that went wrong.
template <double legd_msgs::mode_command_t::*Field>
double decoded(const unsigned char* bytes, std::size_t size) {
  legd_msgs::mode_command_t m{};
  if (!legd::msgs::try_decode(bytes, size, m)) return -1.0;
  return m.*Field;
}

TEST(Codec, DoublesDecodeIntoALocalAtFullOptimisation) {
  EXPECT_EQ(decoded<&legd_msgs::mode_command_t::vx>(kWalkBytes, sizeof kWalkBytes), 0.2);
  EXPECT_EQ(decoded<&legd_msgs::mode_command_t::vy>(kWalkBytes, sizeof kWalkBytes), -0.1);
  EXPECT_EQ(decoded<&legd_msgs::mode_command_t::yaw_rate>(kWalkBytes, sizeof kWalkBytes), 3.141592653589793);
}

TEST(Codec, EveryTypeHasItsOwnFingerprint) {
  const auto all = hashes(legd::testing::AllMessageTypes{});
  EXPECT_EQ(all.size(), 13u);
  EXPECT_EQ(std::set<std::int64_t>(all.begin(), all.end()).size(), all.size());
}

TEST(Codec, DecodingOneTypeAsAnotherFails) {
  const auto bytes = encode(legd::testing::sample_robot_state());
  legd_msgs::joint_command_t wrong{};
  EXPECT_LT(wrong.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
}

// Joint arrays follow num_joints (not a hard-coded 12): 36 bytes per joint in
// robot_state_t (q, dq, tau: 3 x 8; temperature, joint_status, joint_reply_age_us: 3 x 4).
TEST(Codec, RobotStateArraysFollowTheJointCount) {
  const int size12 = legd::testing::sample_robot_state(12).getEncodedSize();
  for (const int n : {0, 1, 18}) {
    SCOPED_TRACE("num_joints " + std::to_string(n));
    const auto sent = legd::testing::sample_robot_state(n);
    EXPECT_EQ(sent.getEncodedSize(), size12 + 36 * (n - 12));
    const auto bytes = encode(sent);
    legd_msgs::robot_state_t received{};
    ASSERT_EQ(received.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
              static_cast<int>(bytes.size()));
    expect_same(sent, received);
  }
}

TEST(Codec, JointCommandAndInfoArraysFollowTheJointCount) {
  for (const int n : {0, 18}) {
    SCOPED_TRACE("num_joints " + std::to_string(n));
    const auto command = legd::testing::sample_joint_command(n);
    legd_msgs::joint_command_t command_back{};
    const auto command_bytes = encode(command);
    ASSERT_GT(
        command_back.decode(command_bytes.data(), 0, static_cast<int>(command_bytes.size())), 0);
    expect_same(command, command_back);

    const auto info = legd::testing::sample_robot_info(n);
    legd_msgs::robot_info_t info_back{};
    const auto info_bytes = encode(info);
    ASSERT_GT(info_back.decode(info_bytes.data(), 0, static_cast<int>(info_bytes.size())), 0);
    expect_same(info, info_back);
  }
}

TEST(Codec, ModeConstantsAreDistinct) {
  using C = legd_msgs::joint_command_t;
  const std::set<int> drive{C::MODE_OFF, C::MODE_FREEZE, C::MODE_DAMPING, C::MODE_TORQUE,
                            C::MODE_JOINT_IMPEDANCE};
  EXPECT_EQ(drive.size(), 5u);
  using M = legd_msgs::mode_command_t;
  const std::set<int> daemon{M::MODE_IDLE,     M::MODE_DAMPING, M::MODE_STAND_UP,
                             M::MODE_CONTROL,  M::MODE_SIT_DOWN, M::MODE_ESTOP,
                             M::MODE_CLEAR_ESTOP};
  EXPECT_EQ(daemon.size(), 7u);
}

TEST(Codec, JointStatusFlagsAreSeparateBits) {
  using S = legd_msgs::robot_state_t;
  const int flags[] = {S::JOINT_ENABLED, S::JOINT_FAULT, S::JOINT_STALE,
                       S::JOINT_OVER_TEMPERATURE, S::JOINT_POSITION_LIMIT,
                       S::JOINT_COMMAND_CLIPPED};
  int seen = 0;
  for (const int flag : flags) {
    EXPECT_EQ(flag & (flag - 1), 0) << flag << " is not a single bit";
    EXPECT_EQ(seen & flag, 0) << flag << " used twice";
    seen |= flag;
  }
}

// ---- defaults.hpp ----

TEST(Defaults, UrlIsHostOnlyMulticast) {
  const std::string url = defaults::kUrl;
  EXPECT_EQ(url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_NE(url.find("ttl=0"), std::string::npos);
  // ttl=0 must be the value in force, not e.g. "ttl=0" followed by a later ttl=1.
  EXPECT_EQ(url.substr(url.find('?')), "?ttl=0");
  EXPECT_EQ(url.rfind("udpm://", 0), 0u);
  EXPECT_EQ(url.find(std::string(defaults::kMulticastGroup) + ":" +
                     std::to_string(defaults::kMulticastPort)),
            7u);
}

TEST(Defaults, MulticastGroupLiesInTheRouteNetnsRunAdds) {
  // kMulticastRoute is a /24: the group's first three octets must be the route's.
  const std::string route = defaults::kMulticastRoute;
  const std::string group = defaults::kMulticastGroup;
  ASSERT_EQ(route.substr(route.size() - 3), "/24");
  const std::string prefix = route.substr(0, route.rfind('.') + 1);  // "239.255.76."
  EXPECT_EQ(group.rfind(prefix, 0), 0u) << group << " not in " << route;
  // And tools/netns-run routes exactly that prefix onto lo.
  std::ifstream script(legd::testing::source_path("tools/netns-run"));
  ASSERT_TRUE(script) << "cannot read tools/netns-run";
  const std::string text{std::istreambuf_iterator<char>(script), {}};
  EXPECT_NE(text.find(route), std::string::npos) << "tools/netns-run does not route " << route;
}

TEST(Defaults, ChannelNamesAreDistinctAndMatchTheRegex) {
  const auto& all = defaults::channel::kAll;
  EXPECT_EQ(std::set<std::string_view>(all.begin(), all.end()).size(), all.size());
  const std::regex legd_channels(defaults::channel::kAllRegex);
  for (const auto channel : all) {
    EXPECT_TRUE(std::regex_match(std::string(channel), legd_channels)) << channel;
  }
}

}  // namespace
