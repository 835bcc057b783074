#pragma once
// Decoding received LCM bytes without letting a malformed message take the process down.
//
// Not real-time safe: decoding strings and arrays allocates.
//
// Why not lcm::LCM::subscribe's typed handlers: the decode() that lcm-gen 1.3.1 generates
// throws std::length_error for a string whose length field is 0 or negative, and LCM
// calls it from inside its C dispatch. The exception escapes handle() and leaves LCM
// marked as "in a handler": the next handle() aborts the process (assertion
// `!lcm->in_handle` in lcm.c, seen with liblcm 1.3.1). So whoever must survive bad input
// (the daemon) subscribes with the raw
// `void (const lcm::ReceiveBuffer*, const std::string&)` handler form and decodes with
// try_decode(), which turns every failure into `false`.
//
// What it cannot catch: 1.3.1's array decoding checks `count * element size` in a plain
// int, so a count above about 2^28 overflows that check and reads out of bounds. That is
// why the types tools send to the daemon (param_get_t, param_set_t, mode_command_t) have
// no variable-length arrays; keep it so (see lcmtypes/README.md).

#include <cstddef>
#include <limits>

namespace legd::msgs {

/// Decodes `size` bytes at `data` (one whole LCM message, fingerprint first) into `out`.
/// Returns true only if the fingerprint is Message's and the bytes decode exactly, with
/// nothing left over. On false, `out` holds unspecified (but valid) values.
template <class Message>
[[nodiscard]] bool try_decode(const void* data, std::size_t size, Message& out) noexcept {
  if (data == nullptr || size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return false;
  }
  try {
    const int length = static_cast<int>(size);
    return out.decode(data, 0, length) == length;
  } catch (...) {  // std::length_error, std::bad_alloc: a malformed message, not our bug
    return false;
  }
}

}  // namespace legd::msgs
