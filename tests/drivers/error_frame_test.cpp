// Error frames are classified into the bus faults the daemon acts on. vcan cannot make
// error frames, so the frames are built here as the kernel delivers them.
#include "legd/drivers/error_frame.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace {

using namespace legd::drivers;

CanFrame error_frame(std::uint32_t cls, std::uint8_t controller_status = 0) {
  CanFrame frame;
  frame.error = true;
  frame.id = cls;
  frame.len = CAN_ERR_DLC;
  frame.data[1] = controller_status;
  return frame;
}

TEST(ErrorFrame, DataFrameIsNoError) {
  CanFrame frame;
  frame.id = CAN_ERR_BUSOFF;  // the same bits in a data frame's id mean nothing
  EXPECT_EQ(classify_error_frame(frame), kErrNone);
}

TEST(ErrorFrame, BusOff) {
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_BUSOFF)), kErrBusOff);
}

TEST(ErrorFrame, ControllerStatusBits) {
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE)),
            kErrPassive);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE)),
            kErrPassive);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING)),
            kErrWarning);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW)),
            kErrRxOverflow);
  // The status byte only counts when the class says "controller problem".
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_ACK, CAN_ERR_CRTL_TX_PASSIVE)), kErrNoAck);
}

TEST(ErrorFrame, SeveralClassesAtOnce) {
  const auto flags = classify_error_frame(
      error_frame(CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_PROT,
                  CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_TX_WARNING));
  EXPECT_EQ(flags, kErrBusOff | kErrPassive | kErrWarning | kErrRestarted | kErrProtocol);
  EXPECT_EQ(classify_error_frame(error_frame(CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB)),
            kErrTxTimeout | kErrOther);
}

TEST(ErrorFrame, CountsIntoBusCounters) {
  BusCounters counters;
  count_error_frame(error_frame(CAN_ERR_BUSOFF), counters);
  count_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE), counters);
  count_error_frame(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING), counters);
  count_error_frame(error_frame(CAN_ERR_ACK), counters);
  EXPECT_EQ(counters.rx_error_frames, 4u);
  EXPECT_EQ(counters.bus_off, 1u);
  EXPECT_EQ(counters.error_passive, 1u);
  EXPECT_EQ(counters.error_warning, 1u);
  EXPECT_EQ(counters.controller_overflow, 0u);
}

}  // namespace
