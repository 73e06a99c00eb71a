// SPDX-License-Identifier: MIT
#include "stm32emu/gpio.hpp"

#include "stm32emu/bits.hpp"
#include "stm32emu/soc.hpp"

namespace headkit::stm32emu {
namespace {

using namespace gpio;

// Reset values (RM0090 8.4): port A's PA13/PA14/PA15 and port B's PB3/PB4 start on their
// debug functions (AF0) with their pulls; every other pin is a floating input.
constexpr int kPortA = 0, kPortB = 1;
constexpr uint32_t kModerResetA = 0xA8000000, kModerResetB = 0x00000280;
constexpr uint32_t kOspeedrResetA = 0x0C000000, kOspeedrResetB = 0x000000C0;
constexpr uint32_t kPupdrResetA = 0x64000000, kPupdrResetB = 0x00000100;

const RegisterName kNames[] = {{kModer, "MODER"}, {kOtyper, "OTYPER"}, {kOspeedr, "OSPEEDR"}, {kPupdr, "PUPDR"},
                               {kIdr, "IDR"},     {kOdr, "ODR"},       {kBsrr, "BSRR"},       {kLckr, "LCKR"},
                               {kAfrl, "AFRL"},   {kAfrh, "AFRH"}};
constexpr uint32_t kHalfMask = 0xFFFF;

uint32_t two_bits(uint32_t reg, int pin) { return (reg >> (kTwoBits * static_cast<uint32_t>(pin))) & kTwoBitMask; }

}  // namespace

Gpio::Gpio(int port, uint32_t base, ClockGate gate) : Peripheral("GPIO", base, kBlockSize, gate), port_(port) {
  reset();
}

void Gpio::reset() {
  moder_ = port_ == kPortA ? kModerResetA : port_ == kPortB ? kModerResetB : 0;
  ospeedr_ = port_ == kPortA ? kOspeedrResetA : port_ == kPortB ? kOspeedrResetB : 0;
  pupdr_ = port_ == kPortA ? kPupdrResetA : port_ == kPortB ? kPupdrResetB : 0;
  otyper_ = odr_ = lckr_ = afr_[0] = afr_[1] = 0;
}

const char* Gpio::register_name(uint32_t offset) const { return find_register_name(kNames, offset); }

PinConfig Gpio::config(int pin) const {
  PinConfig c;
  c.mode = static_cast<PinMode>(two_bits(moder_, pin));
  const auto p = static_cast<uint32_t>(pin);
  c.af = static_cast<uint8_t>((afr_[p / kPinsPerAfr] >> (kAfBits * (p % kPinsPerAfr))) & kAfMask);
  c.open_drain = ((otyper_ >> p) & 1u) != 0;
  c.speed = static_cast<uint8_t>(two_bits(ospeedr_, pin));
  c.pull = static_cast<uint8_t>(two_bits(pupdr_, pin));
  return c;
}

bool Gpio::read(uint32_t offset, uint32_t& value) {
  switch (offset) {
    case kModer: value = moder_; return true;
    case kOtyper: value = otyper_; return true;
    case kOspeedr: value = ospeedr_; return true;
    case kPupdr: value = pupdr_; return true;
    case kIdr: {
      // The input data register samples the pins, whatever drives them (RM0090 8.3.10:
      // an alternate-function pin's IDR still reads the pin). A PWM pin reads its level now.
      soc().sample_inputs();
      value = 0;
      for (int pin = 0; pin < kPinsPerPort; ++pin) {
        const PinState s = state_[static_cast<size_t>(pin)];
        const bool high = s.level == PinLevel::high || (s.level == PinLevel::pwm && s.duty >= 0.5f);
        if (high) value |= bit(static_cast<uint32_t>(pin));
      }
      return true;
    }
    case kOdr: value = odr_; return true;
    case kBsrr: value = 0; return true;
    case kLckr: value = lckr_; return true;
    case kAfrl: value = afr_[0]; return true;
    case kAfrh: value = afr_[1]; return true;
    default: return false;
  }
}

bool Gpio::write(uint32_t offset, uint32_t value, uint32_t lanes) {
  std::array<PinConfig, kPinsPerPort> before;
  for (int pin = 0; pin < kPinsPerPort; ++pin) before[static_cast<size_t>(pin)] = config(pin);
  switch (offset) {
    case kModer: moder_ = merge_lanes(moder_, value, lanes); break;
    case kOtyper: otyper_ = merge_lanes(otyper_, value, lanes) & kHalfMask; break;
    case kOspeedr: ospeedr_ = merge_lanes(ospeedr_, value, lanes); break;
    case kPupdr: pupdr_ = merge_lanes(pupdr_, value, lanes); break;
    case kIdr: return true;  // read-only
    case kOdr: odr_ = merge_lanes(odr_, value, lanes) & kHalfMask; break;
    case kBsrr: {
      const uint32_t w = value & lanes;
      // BR first, then BS: a pin in both is set (RM0090 8.4.7).
      odr_ &= ~(w >> kResetHalf);
      odr_ |= w & kHalfMask;
      break;
    }
    case kLckr: lckr_ = merge_lanes(lckr_, value, lanes); break;
    case kAfrl: afr_[0] = merge_lanes(afr_[0], value, lanes); break;
    case kAfrh: afr_[1] = merge_lanes(afr_[1], value, lanes); break;
    default: return false;
  }
  log_config_changes(before);
  soc().refresh_pins();
  return true;
}

void Gpio::log_config_changes(const std::array<PinConfig, kPinsPerPort>& before) {
  for (int pin = 0; pin < kPinsPerPort; ++pin) {
    const PinConfig now = config(pin);
    if (now != before[static_cast<size_t>(pin)]) soc().pin_configs.push_back({soc().stamp(), {port_, pin}, now});
  }
}

}  // namespace headkit::stm32emu
