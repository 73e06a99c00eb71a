// SPDX-License-Identifier: MIT
// The world one emulation runs in: the crystal fitted and how it starts, the LSI's actual
// frequency (the datasheet's 17-47 kHz), the silicon revision, the reset flags and option
// bytes the part powers up with, the e-stop and the host cable. Everything a test varies
// to show that the image copes.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace headkit::stm32emu {

// DBGMCU_IDCODE.REV_ID of the STM32F405/407 (RM0090 38.6.1).
enum class Revision : uint16_t { a = 0x1000, z = 0x1001, rev1 = 0x1003, rev2 = 0x1007, y = 0x100F };

// RCC_CSR reset flags (RM0090 7.3.21), to preset the cause of the boot.
namespace reset_flag {
inline constexpr uint32_t kBor = 1u << 25, kPin = 1u << 26, kPor = 1u << 27, kSoftware = 1u << 28, kIwdg = 1u << 29,
                          kWwdg = 1u << 30, kLowPower = 1u << 31;
inline constexpr uint32_t kPowerOn = kPor | kPin | kBor;  // RCC_CSR's value after a power-on reset
}  // namespace reset_flag

// The LSI at the datasheet's limits (DS8626 table 37: 17, 32, 47 kHz).
inline constexpr double kLsiMin_hz = 17000, kLsiTyp_hz = 32000, kLsiMax_hz = 47000;
// FLASH_OPTCR as ST ships the part: read protection off (0xAA), BOR off (BOR_LEV 11),
// software watchdog, no write protection (RM0090 3.7.1).
inline constexpr uint32_t kFactoryOptionBytes = 0x0FFFAAED;

// The board's crystal, its typical start-up, the PLL's typical lock time (DS8626 tables 36
// and 41), and the host adapter's rate.
inline constexpr uint32_t kBoardCrystal_hz = 8000000;
inline constexpr double kHseStartupTypical_s = 2e-3, kPllLockTypical_s = 100e-6;
inline constexpr uint32_t kHostBaud_hz = 921600;
// Erasing and programming at x32 (DS8626 "Flash memory programming", typical): a 16 KiB
// sector 250 ms (64 KiB: 550 ms, 128 KiB: 1 s), a word 16 us.
inline constexpr double kFlashErase16KTypical_s = 0.25, kFlashProgramWordTypical_s = 16e-6;

// A random power-up angle keeps this far inside the hard stops.
inline constexpr double kStartClearance_deg = 0.5;

struct Scenario {
  uint32_t hse_hz = kBoardCrystal_hz;                          // the crystal fitted
  std::optional<double> hse_startup_s = kHseStartupTypical_s;  // nullopt: the crystal never starts
  double pll_lock_s = kPllLockTypical_s;                       // PLLRDY after PLLON (datasheet: 75-200 us)
  double lsi_hz = kLsiTyp_hz;
  Revision revision = Revision::rev2;
  uint32_t reset_flags = reset_flag::kPowerOn;
  uint32_t option_bytes = kFactoryOptionBytes;
  uint64_t ram_seed = 1;  // the power-on contents of SRAM and CCM (pseudo-random, not zero)
  // Where the three joints power up (alt, az_left, az_right): each at a random angle between
  // its hard stops (kStartClearance_deg clear of them) drawn from `start_seed`, unless
  // `start_deg` places them. The encoders count from there: the image must home.
  uint64_t start_seed = 1;
  std::optional<std::array<double, 3>> start_deg;
  // A write through the AHB-APB bridge reaches the peripheral this many of its bus clock
  // cycles later, unless a DSB or a read on that bus waits for it: an interrupt flag cleared
  // just before an exception return is still set when the NVIC samples the line.
  uint32_t apb_write_latency_pclk = 3;
  bool estop_pressed = false;         // the e-stop contact open (or its wire broken)
  bool host_connected = true;         // the host drives the RX line (idle high); false: the pin floats
  uint32_t host_baud = kHostBaud_hz;  // the host adapter's rate, exact
  bool external_tick = false;         // TIM6 updates only when a test raises them (Machine::raise_tim6_update)
  // At a circular stream's wrap NDTR passes through 0 before its reload (RM0090 10.3.10);
  // on the part a read must land in that instant. With this set, the first CPU read of
  // NDTR after every wrap returns 0: the worst case, every time.
  bool dma_ndtr_zero_at_wrap = false;
  // How long FLASH_SR.BSY stays set: a 16 KiB sector's erase at x32 (the larger sectors in
  // proportion to the datasheet's figures; x16 and x8 slower as it gives), a word's program.
  double flash_erase_16k_s = kFlashErase16KTypical_s;
  double flash_program_word_s = kFlashProgramWordTypical_s;
};

}  // namespace headkit::stm32emu
