// SPDX-License-Identifier: MIT
// The STM32F4 timers in one model, by kind (RM0090 chapters 17-20):
//   advanced (TIM1, TIM8): PWM channels with CCR/ARR/PSC preload taken at the update event,
//     the repetition counter, the main output enable MOE with the break input (BKE, BKP,
//     AOE) acting in hardware the moment the BKIN pin's level says so, and the off-state
//     levels (OSSI, OSSR, OISx) the outputs take with MOE off;
//   general (TIM2-TIM5): the same time base and channels, and encoder mode (SMS 1-3) whose
//     counter follows the encoder wired to the pins routed to CH1/CH2 (the plant's count);
//     input capture of the encoder's index on a channel routed from an index pin (CCxS 01,
//     CCxE; RM0090 18.3.5): each index edge latches the counter as it was at the edge into
//     CCRx and sets CCxIF, an edge while CCxIF is set also CCxOF; reading CCRx clears
//     CCxIF. Captures are taken when the timer is next accessed (its registers read or
//     written), exact in value; their interrupt, the input prescaler and both-edge capture
//     are findings (Rule::unmodelled), the input filter is not modelled (the index pulse
//     lasts a whole count, far longer than its 8 samples);
//   basic (TIM6, TIM7): the time base and its update interrupt only.
// Time is exact: an update every (PSC+1)(ARR+1)(RCR+1) timer clocks of the APB timer clock.
// Updates nobody listens to (no interrupt, no preload pending) are taken lazily.
#pragma once

#include <cstdint>

#include "stm32emu/bits.hpp"
#include "stm32emu/datasheet.hpp"
#include "stm32emu/findings.hpp"
#include "stm32emu/peripheral.hpp"

namespace headkit::stm32emu {

namespace tim {
inline constexpr uint32_t kCr1 = 0x00, kCr2 = 0x04, kSmcr = 0x08, kDier = 0x0C, kSr = 0x10, kEgr = 0x14, kCcmr1 = 0x18,
                          kCcmr2 = 0x1C, kCcer = 0x20, kCnt = 0x24, kPsc = 0x28, kArr = 0x2C, kRcr = 0x30, kCcr1 = 0x34,
                          kBdtr = 0x44, kDcr = 0x48, kDmar = 0x4C, kOr = 0x50;
inline constexpr uint32_t kCen = 0, kUdis = 1, kUrs = 2, kOpm = 3, kArpe = 7;
inline constexpr Field kCms{5, 2};
inline constexpr uint32_t kUie = 0, kBie = 7;  // DIER
inline constexpr uint32_t kUif = 0, kBif = 7;  // SR
inline constexpr uint32_t kUg = 0, kBg = 7;    // EGR
inline constexpr Field kSms{0, 3};
inline constexpr uint32_t kSmsEncoderTi2 = 1, kSmsEncoderTi1 = 2, kSmsEncoderBoth = 3;
// CCMRx: per channel a byte: CCxS[1:0], OCxPE bit 3, OCxM[6:4].
inline constexpr uint32_t kChannelBits = 8, kChannelByteMask = 0xFF;
inline constexpr uint32_t kPscMask = 0xFFFF, kRcrMask = 0xFF;
inline constexpr Field kCcS{0, 2}, kOcM{4, 3};
inline constexpr uint32_t kOcPe = 3;
inline constexpr uint32_t kOcFrozen = 0, kOcForcedInactive = 4, kOcForcedActive = 5, kOcPwm1 = 6, kOcPwm2 = 7;
// CCER: per channel a nibble: CCxE bit 0, CCxP bit 1.
inline constexpr uint32_t kCcerBits = 4, kCcE = 0, kCcP = 1, kCcNp = 3;
// SR: CCxIF at bit x, CCxOF at bit 8 + x (x = 1..4); DIER: CCxIE at bit x.
inline constexpr uint32_t kCc1If = 1, kCc1Of = 9, kCc1Ie = 1;
inline constexpr Field kIcPsc{2, 2};
// BDTR
inline constexpr uint32_t kOssi = 10, kOssr = 11, kBke = 12, kBkp = 13, kAoe = 14, kMoe = 15;
inline constexpr Field kLock{8, 2};
// CR2: OISx at 8 + 2 (x - 1)
inline constexpr uint32_t kOis1 = 8;
inline constexpr int kChannels = 4;
}  // namespace tim

enum class TimerKind : uint8_t { advanced, general, basic };

struct TimerWiring {
  TimerKind kind;
  int number;                            // 1..8: TIMn
  bool apb2;                             // TIM1, TIM8: the APB2 timer clock; else APB1's
  uint32_t counter_bits;                 // 16, or 32 for TIM2/TIM5
  int irq_up, irq_brk, irq_cc, irq_trg;  // -1 where the timer has none; general and basic: irq_up only
  uint32_t dbg_freeze_bit;               // in DBGMCU_APB1_FZ or _APB2_FZ
  Signal ch_signal[tim::kChannels];      // the signals of CH1..CH4 (Signal::none if not tabled)
  Signal bkin_signal;
};

class Timer final : public Peripheral {
 public:
  Timer(const char* name, uint32_t base, ClockGate gate, const TimerWiring& wiring);

  bool read(uint32_t offset, uint32_t& value) override;
  bool write(uint32_t offset, uint32_t value, uint32_t lanes) override;
  const char* register_name(uint32_t offset) const override;
  void reset() override;
  uint64_t next_event_fs() const override;
  void run_until(uint64_t now_fs) override;
  void irq_lines(IrqLines& lines) const override;

  const TimerWiring& wiring() const { return wiring_; }
  // The channel's pin state when the signal is routed out (ch 0-3); `drives` false when the
  // channel is an input (CCxS != 0) and so does not drive its pin.
  bool channel_drives(int ch) const;
  PinState channel_output(int ch) const;
  bool moe() const { return is_set(bdtr_, tim::kMoe); }
  uint32_t bdtr() const { return bdtr_; }
  uint32_t cr1() const { return cr1_; }
  uint32_t cr2() const { return cr2_; }
  uint32_t arr_active() const { return arr_active_; }
  uint32_t ccr_active(int ch) const { return ccr_active_[ch]; }
  uint32_t psc() const { return psc_; }
  uint32_t arr() const { return arr_; }
  uint32_t dier() const { return dier_; }
  bool running() const { return is_set(cr1_, tim::kCen); }
  // The period of the update event, in fs (0 if the timer clock is off).
  uint64_t update_period_fs() const;
  uint64_t updates() const { return updates_; }

  // The break input's level changed (or its routing): act as the hardware does. True if
  // it took MOE away.
  bool evaluate_break();
  // A test's update event (Scenario::external_tick): the counter overflows now.
  void raise_update();
  // The core halted by a debugger: counting stops if DBGMCU freezes this timer.
  void set_halted(bool halted);

 private:
  uint64_t timer_clock_hz() const;
  void catch_up(uint64_t now_fs);
  void update_event(uint64_t at_fs, bool by_software);
  bool preload_pending() const;
  bool automatic_updates() const;
  bool break_active() const;
  bool frozen() const { return halted_ && frozen_by_debugger_; }
  uint32_t counter_now(uint64_t now_fs);
  void set_counter(uint32_t value, uint64_t now_fs);
  bool encoder_mode() const;
  void rebase_encoder();
  uint32_t encoder_counter_at(int64_t position) const;
  bool capturing(int ch) const;
  void take_captures();
  void capture(int ch, uint32_t new_edges, uint32_t value);
  uint32_t counter_mask() const;

  TimerWiring wiring_;
  uint32_t cr1_ = 0, cr2_ = 0, smcr_ = 0, dier_ = 0, sr_ = 0, ccmr_[2] = {}, ccer_ = 0, psc_ = 0, arr_ = 0, rcr_ = 0,
           ccr_[tim::kChannels] = {}, bdtr_ = 0, dcr_ = 0, or_ = 0;
  uint32_t psc_active_ = 0, arr_active_ = 0, rcr_active_ = 0, ccr_active_[tim::kChannels] = {};
  uint64_t origin_fs_ = 0;  // when the counter was 0 (counting from the last update)
  uint32_t cnt_ = 0;        // the counter while it stands (stopped, frozen, encoder base)
  uint64_t updates_ = 0;
  bool halted_ = false, frozen_by_debugger_ = false;
  uint64_t halted_at_fs_ = 0;
  // Encoder mode: the counter at the last rebase, and the encoder's position then.
  uint32_t encoder_base_cnt_ = 0;
  int64_t encoder_base_position_ = 0;
  bool encoder_based_ = false;
  // Input capture: the index edges already taken per channel (known: since capture began).
  uint32_t edges_taken_[tim::kChannels] = {};
  bool edges_known_[tim::kChannels] = {};
};

}  // namespace headkit::stm32emu
