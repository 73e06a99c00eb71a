// SPDX-License-Identifier: MIT
// The device integration tests' fixture: each test gets a fresh headkit-sim or QEMU head
// (the QEMU half skipped when its image is absent, failed when HEADKIT_REQUIRE_QEMU is set).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>

#include "device_process.hpp"
#include "headkit/device/head_client.hpp"

namespace headkit::device {

using cli::DeviceProcess;

// The build's paths, unless the environment names others.
inline const bool g_defaults = [] {
  setenv("HEADKIT_SIM", HEADKIT_SIM_DEFAULT, 0);
  setenv("HEADKIT_QEMU_HEAD", HEADKIT_QEMU_HEAD_DEFAULT, 0);
  setenv("HEADKIT_QEMU_IMAGE", HEADKIT_QEMU_IMAGE_DEFAULT, 0);
  return true;
}();

inline bool qemu_image_present() {
  const char* image = std::getenv("HEADKIT_QEMU_IMAGE");
  return image != nullptr && access(image, R_OK) == 0;
}

// Skips the test when a device of this kind cannot run here (the QEMU image absent), or
// fails it if HEADKIT_REQUIRE_QEMU is set. Called from a SetUp: the body runs only if not.
inline void require_device(DeviceProcess::Kind kind) {
  if (kind == DeviceProcess::Kind::qemu && !(qemu_image_present() && DeviceProcess::available(kind))) {
    if (std::getenv("HEADKIT_REQUIRE_QEMU")) FAIL() << "HEADKIT_REQUIRE_QEMU is set but the QEMU image cannot run";
    GTEST_SKIP() << "no QEMU image (set HEADKIT_QEMU_IMAGE, build it with the arm-cortex-m4 preset)";
  }
}

class HeadDevice : public testing::TestWithParam<DeviceProcess::Kind> {
 protected:
  void SetUp() override {
    require_device(GetParam());
    if (!HasFatalFailure() && !IsSkipped()) device_ = std::make_unique<DeviceProcess>(GetParam());
  }
  // A head that powered up somewhere (headkit-sim and the QEMU head start at a random
  // place, its seed in the test's log) and is homed before the test drives it, as a user's
  // program must: so every device test homes. connect_unhomed: as it powered up.
  std::unique_ptr<HeadClient> connect(const SessionOptions& options = {}) {
    auto head = connect_unhomed(options);
    if (!head->homed()) head->home();  // once per power-up: it stays homed across sessions
    return head;
  }
  std::unique_ptr<HeadClient> connect_unhomed(const SessionOptions& options = {}) {
    return HeadClient::open(device_->port(), 1000, options);
  }
  std::unique_ptr<DeviceProcess> device_;
};

inline std::string device_name(const testing::TestParamInfo<DeviceProcess::Kind>& p) {
  return p.param == DeviceProcess::Kind::sim ? "sim" : "qemu";
}

}  // namespace headkit::device
