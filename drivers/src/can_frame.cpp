#include "legd/drivers/can_frame.hpp"

namespace legd::drivers {

const char* to_string(FrameError error) {
  switch (error) {
    case FrameError::kNone:
      return "valid";
    case FrameError::kIdOutOfRange:
      return "identifier out of range (11-bit standard or 29-bit extended)";
    case FrameError::kLengthTooLong:
      return "payload longer than 8 bytes (classic) or 64 bytes (FD)";
    case FrameError::kInvalidFdLength:
      return "FD length not 0..8, 12, 16, 20, 24, 32, 48 or 64";
    case FrameError::kBrsWithoutFd:
      return "bit rate switch on a classic frame";
    case FrameError::kErrorFrame:
      return "error frames cannot be sent";
    case FrameError::kFdNotEnabled:
      return "FD frame on a bus opened without CAN FD";
  }
  return "unknown frame error";
}

}  // namespace legd::drivers
