// SPDX-License-Identifier: MIT
// The device client's errors (headkit/device/errors.hpp): one base for everything the
// head or its link did, apart from the caller's own bad arguments; each carries what a
// program needs to act on it, not only a message.
#include <gtest/gtest.h>

#include <cerrno>
#include <type_traits>

#include "headkit/device/errors.hpp"

namespace headkit::device {
namespace {

using protocol::AxisState;
using protocol::FaultCode;

template <class E>
constexpr bool is_device_error = std::is_base_of_v<DeviceError, E>&& std::is_base_of_v<Error, E>;

static_assert(is_device_error<PortUnavailable> && is_device_error<DeviceLost> && is_device_error<SessionTakenOver> &&
              is_device_error<CommandRefused> && is_device_error<DeviceTimeout> && is_device_error<LinkBehind> &&
              is_device_error<ProtocolError> && is_device_error<DeviceFault>);
static_assert(std::is_base_of_v<DeviceLost, SessionTakenOver>, "taken over is a way of being lost: reconnect()");
static_assert(!std::is_base_of_v<InvalidArgument, PortUnavailable>, "a port that will not open is no bad argument");
static_assert(!std::is_base_of_v<DeviceError, InvalidArgument>);

TEST(DeviceErrors, APortThatWillNotOpenNamesThePortAndTheOsReason) {
  const PortUnavailable e("/dev/ttyACM0", "Permission denied", EACCES);
  EXPECT_EQ(std::string(e.what()), "cannot open /dev/ttyACM0: Permission denied");
  EXPECT_EQ(e.port(), "/dev/ttyACM0");
  EXPECT_EQ(e.os_reason(), "Permission denied");
  EXPECT_EQ(e.os_error(), EACCES);
  try {
    throw e;
  } catch (const DeviceError& caught) {
    EXPECT_STREQ(caught.what(), e.what());
  }
}

TEST(DeviceErrors, ADeviceFaultCarriesEachAxisStateAndCodes) {
  std::array<AxisFault, protocol::kAxes> axes;
  axes[0] = {AxisState::fault, {FaultCode::encoder}};
  axes[1] = {AxisState::fault, {}};
  axes[2] = {AxisState::fault, {FaultCode::stall, FaultCode::overspeed}};
  const DeviceFault e("the head faulted", axes, {FaultCode::encoder, FaultCode::stall, FaultCode::overspeed});
  ASSERT_EQ(e.axes().size(), 3u);
  EXPECT_EQ(e.axes()[0].codes, std::vector<FaultCode>{FaultCode::encoder});
  EXPECT_TRUE(e.axes()[1].codes.empty());
  EXPECT_EQ(e.axes()[2].codes.size(), 2u);
  EXPECT_EQ(e.axes()[2].state, AxisState::fault);
  EXPECT_EQ(e.faults(), (std::vector<std::string>{"encoder", "stall", "overspeed"}));
  EXPECT_EQ(e.codes().size(), 3u);
}

TEST(DeviceErrors, LinkBehindSaysHowManyTargetsAndHowLate) {
  const LinkBehind e("hold_gaze: behind", 34, 103.5);
  EXPECT_EQ(e.refused(), 34u);
  EXPECT_DOUBLE_EQ(e.behind_ms(), 103.5);
  const LinkBehind bare("behind");
  EXPECT_EQ(bare.refused(), 0u);
}

TEST(DeviceErrors, ARefusalKeepsItsReason) {
  const CommandRefused e("enable refused", protocol::NakReason::not_at_rest);
  EXPECT_EQ(e.reason(), protocol::NakReason::not_at_rest);
  EXPECT_STREQ(e.what(), "enable refused");
}

}  // namespace
}  // namespace headkit::device
