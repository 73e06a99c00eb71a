// SPDX-License-Identifier: MIT
#include "stm32emu/timer.hpp"

#include <string>

#include "stm32emu/soc.hpp"

namespace headkit::stm32emu {
namespace {

using namespace tim;

constexpr uint32_t kCounter16Mask = 0xFFFF;
constexpr int kExternalTickTimer = 6;
constexpr uint32_t kCcIrqFlags = 0x1E;       // CC1IF..CC4IF
constexpr uint32_t kTrgComIrqFlags = 0x60;   // COMIF, TIF
constexpr uint32_t kGeneralIrqFlags = 0x5F;  // UIF, CCxIF, TIF
constexpr uint32_t kCcsInput = 1;            // CCxS 01: the channel is an input on TIx
const RegisterName kNames[] = {{kCr1, "CR1"},        {kCr2, "CR2"},   {kSmcr, "SMCR"},     {kDier, "DIER"},
                               {kSr, "SR"},          {kEgr, "EGR"},   {kCcmr1, "CCMR1"},   {kCcmr2, "CCMR2"},
                               {kCcer, "CCER"},      {kCnt, "CNT"},   {kPsc, "PSC"},       {kArr, "ARR"},
                               {kRcr, "RCR"},        {kCcr1, "CCR1"}, {kCcr1 + 4, "CCR2"}, {kCcr1 + 8, "CCR3"},
                               {kCcr1 + 12, "CCR4"}, {kBdtr, "BDTR"}, {kDcr, "DCR"},       {kDmar, "DMAR"},
                               {kOr, "OR"}};

uint32_t channel_byte(const uint32_t (&ccmr)[2], int ch) {
  return (ccmr[ch / 2] >> (kChannelBits * static_cast<uint32_t>(ch % 2))) & kChannelByteMask;
}
PinState level_of(float duty) {
  if (duty <= 0) return {PinLevel::low, 0, true};
  if (duty >= 1) return {PinLevel::high, 1, true};
  return {PinLevel::pwm, duty, true};
}

}  // namespace

Timer::Timer(const char* name, uint32_t base, ClockGate gate, const TimerWiring& wiring)
    : Peripheral(name, base, kBlockSize, gate), wiring_(wiring) {
  reset();
}

uint32_t Timer::counter_mask() const { return wiring_.counter_bits == kWordBits ? kAllOnes : kCounter16Mask; }

void Timer::reset() {
  for (int ch = 0; ch < kChannels; ++ch) edges_known_[ch] = false;
  cr1_ = cr2_ = smcr_ = dier_ = sr_ = ccer_ = psc_ = rcr_ = bdtr_ = dcr_ = or_ = 0;
  ccmr_[0] = ccmr_[1] = 0;
  for (int ch = 0; ch < kChannels; ++ch) ccr_[ch] = ccr_active_[ch] = 0;
  arr_ = arr_active_ = counter_mask();
  psc_active_ = rcr_active_ = 0;
  origin_fs_ = 0;
  cnt_ = 0;
  encoder_based_ = false;
}

const char* Timer::register_name(uint32_t offset) const { return find_register_name(kNames, offset); }

uint64_t Timer::timer_clock_hz() const {
  const Clocks c = soc().rcc.clocks();
  return wiring_.apb2 ? c.apb2_timer_hz : c.apb1_timer_hz;
}

uint64_t Timer::update_period_fs() const {
  const uint64_t clk = timer_clock_hz();
  if (clk == 0) return 0;
  const uint64_t repetitions = wiring_.kind == TimerKind::advanced ? uint64_t{rcr_active_} + 1 : 1;
  const bool centre = kCms.get(cr1_) != 0;
  const uint64_t counts = centre ? uint64_t{arr_active_} : uint64_t{arr_active_} + 1;
  return fs_of_clocks((uint64_t{psc_active_} + 1) * counts * repetitions, clk);
}

bool Timer::encoder_mode() const {
  const uint32_t sms = kSms.get(smcr_);
  return wiring_.kind == TimerKind::general && sms >= kSmsEncoderTi2 && sms <= kSmsEncoderBoth;
}

bool Timer::automatic_updates() const {
  if (!running() || frozen() || encoder_mode()) return false;
  return !(wiring_.number == kExternalTickTimer && soc().external_tick());
}

bool Timer::preload_pending() const {
  if (psc_ != psc_active_ || rcr_ != rcr_active_) return true;
  if (is_set(cr1_, kArpe) && arr_ != arr_active_) return true;
  for (int ch = 0; ch < kChannels; ++ch) {
    if (is_set(channel_byte(ccmr_, ch), kOcPe) && ccr_[ch] != ccr_active_[ch]) return true;
  }
  return false;
}

uint64_t Timer::next_event_fs() const {
  if (!automatic_updates()) return kNever;
  const uint64_t period = update_period_fs();
  if (period == 0) return kNever;
  const bool wanted = is_set(dier_, kUie) || preload_pending() || is_set(cr1_, kOpm) ||
                      (wiring_.kind == TimerKind::advanced && is_set(bdtr_, kAoe) && !moe());
  return wanted ? origin_fs_ + period : kNever;
}

void Timer::run_until(uint64_t now_fs) { catch_up(now_fs); }

void Timer::catch_up(uint64_t now_fs) {
  while (automatic_updates()) {
    const uint64_t period = update_period_fs();
    if (period == 0 || origin_fs_ + period > now_fs) return;
    if (!preload_pending() && !(wiring_.kind == TimerKind::advanced && is_set(bdtr_, kAoe))) {
      // Identical periods ahead: jump to the last one due.
      const uint64_t n = (now_fs - origin_fs_) / period;
      origin_fs_ += (n - 1) * period;
      updates_ += n - 1;
    }
    update_event(origin_fs_ + period, false);
  }
}

void Timer::update_event(uint64_t at_fs, bool by_software) {
  origin_fs_ = at_fs;
  cnt_ = 0;
  ++updates_;
  bool outputs_changed = false;
  if (!is_set(cr1_, kUdis)) {
    psc_active_ = psc_;
    rcr_active_ = rcr_;
    if (is_set(cr1_, kArpe) && arr_active_ != arr_) arr_active_ = arr_, outputs_changed = true;
    for (int ch = 0; ch < kChannels; ++ch) {
      if (is_set(channel_byte(ccmr_, ch), kOcPe) && ccr_active_[ch] != ccr_[ch]) {
        ccr_active_[ch] = ccr_[ch];
        outputs_changed = true;
      }
    }
    if (!(by_software && is_set(cr1_, kUrs))) sr_ |= bit(kUif);
    // Automatic output enable: MOE comes back at the update once the break has gone.
    if (wiring_.kind == TimerKind::advanced && is_set(bdtr_, kAoe) && !moe() && !break_active()) {
      bdtr_ |= bit(kMoe);
      outputs_changed = true;
    }
  }
  if (is_set(cr1_, kOpm) && !by_software) cr1_ &= ~bit(kCen);
  if (outputs_changed) soc().refresh_pins();
  if (encoder_mode()) rebase_encoder();
}

uint32_t Timer::counter_now(uint64_t now_fs) {
  if (encoder_mode()) {
    const bool inputs = kCcS.get(channel_byte(ccmr_, 0)) == kCcsInput && kCcS.get(channel_byte(ccmr_, 1)) == kCcsInput;
    const auto position = soc().encoder_position(*this);
    if (!running() || !encoder_based_ || !inputs || !position) return cnt_;
    return encoder_counter_at(*position);
  }
  if (!running() || frozen()) return cnt_;
  const uint64_t clk = timer_clock_hz();
  if (clk == 0) return cnt_;
  const Wide counts = static_cast<Wide>(now_fs - origin_fs_) * clk /
                      (static_cast<Wide>(psc_active_ + 1) * kFsPerSecond);
  return static_cast<uint32_t>(counts) & counter_mask();
}

// The encoder-mode counter when the encoder is at `position` (from the last rebase).
uint32_t Timer::encoder_counter_at(int64_t position) const {
  int64_t delta = position - encoder_base_position_;
  if (kSms.get(smcr_) != kSmsEncoderBoth)
    delta = delta >= 0 ? delta / 2 : -((-delta + 1) / 2);  // x2: one input's edges
  const bool reversed = is_set(ccer_, kCcP) != is_set(ccer_, kCcerBits + kCcP);
  if (reversed) delta = -delta;
  const int64_t modulus = static_cast<int64_t>(arr_active_) + 1;
  int64_t value = (static_cast<int64_t>(encoder_base_cnt_) + delta) % modulus;
  if (value < 0) value += modulus;
  return static_cast<uint32_t>(value);
}

bool Timer::capturing(int ch) const {
  const auto c = static_cast<uint32_t>(ch);
  return kCcS.get(channel_byte(ccmr_, ch)) == kCcsInput && is_set(ccer_, kCcerBits * c + kCcE);
}

// The index edges since the last look, on every capturing channel routed from an index
// pin. A channel starts counting edges when it starts capturing (the CCMR/CCER write).
void Timer::take_captures() {
  if (wiring_.kind != TimerKind::general) return;
  for (int ch = 0; ch < kChannels; ++ch) {
    const auto seen = capturing(ch) ? soc().index_edges(*this, wiring_.ch_signal[ch]) : std::nullopt;
    if (!seen) {
      edges_known_[ch] = false;
      continue;
    }
    const uint32_t new_edges = seen->edges - edges_taken_[ch];  // wrapping
    edges_taken_[ch] = seen->edges;
    const bool known = edges_known_[ch];
    edges_known_[ch] = true;
    if (!known || new_edges == 0) continue;
    // The counter as it was at the edge: an encoder-mode counter follows the position
    // alone; a stopped one stood still. Any other counter's value then is not known here.
    uint32_t value = cnt_;
    if (encoder_mode() && running() && encoder_based_) {
      value = encoder_counter_at(seen->position);
    } else if (running()) {
      const std::string what = std::string(name()) + " captures the index while not counting its encoder";
      soc().finding(Rule::unmodelled, what + ": the count at the edge is not modelled");
    }
    capture(ch, new_edges, value);
  }
}

void Timer::capture(int ch, uint32_t new_edges, uint32_t value) {
  const auto c = static_cast<uint32_t>(ch);
  const uint32_t setting = channel_byte(ccmr_, ch);
  const bool both_edges = is_set(ccer_, kCcerBits * c + kCcP) && is_set(ccer_, kCcerBits * c + kCcNp);
  if (kIcPsc.get(setting) != 0 || both_edges || is_set(dier_, kCc1Ie + c)) {
    soc().finding(Rule::unmodelled, std::string(name()) + ".CH" + std::to_string(ch + 1) +
                                        ": an index capture with its prescaler, on both edges or with its "
                                        "interrupt is not modelled");
  }
  ccr_[ch] = ccr_active_[ch] = value & counter_mask();
  // An edge while CCxIF is still set, or more than one since the last look: overcapture.
  if (is_set(sr_, kCc1If + c) || new_edges > 1) sr_ |= bit(kCc1Of + c);
  sr_ |= bit(kCc1If + c);
}

void Timer::set_counter(uint32_t value, uint64_t now_fs) {
  cnt_ = value & counter_mask();
  if (encoder_mode()) {
    rebase_encoder();
    return;
  }
  const uint64_t clk = timer_clock_hz();
  if (running() && clk != 0) {
    const uint64_t back = fs_of_clocks(uint64_t{cnt_} * (psc_active_ + 1), clk);
    origin_fs_ = now_fs >= back ? now_fs - back : 0;
  }
}

void Timer::rebase_encoder() {
  take_captures();  // edges before the rebase latch the counter as it was
  const auto position = soc().encoder_position(*this);
  encoder_base_cnt_ = cnt_;
  encoder_based_ = position.has_value();
  encoder_base_position_ = position.value_or(0);
}

bool Timer::break_active() const {
  if (wiring_.kind != TimerKind::advanced || !is_set(bdtr_, kBke)) return false;
  const int active_level = is_set(bdtr_, kBkp) ? 1 : 0;
  return soc().input_level(wiring_.bkin_signal) == active_level;
}

bool Timer::evaluate_break() {
  if (!break_active()) return false;
  const bool was = moe();
  bdtr_ &= ~bit(kMoe);  // asynchronous: the outputs go to their off state at once
  if (was) sr_ |= bit(kBif);
  return was;
}

void Timer::raise_update() {
  catch_up(soc().now_fs());
  update_event(soc().now_fs(), false);
}

void Timer::set_halted(bool halted) {
  const uint64_t now = soc().now_fs();
  if (halted == halted_) return;
  if (halted) {
    catch_up(now);
    const uint32_t freeze_bit = wiring_.dbg_freeze_bit;
    frozen_by_debugger_ = is_set(wiring_.apb2 ? soc().dbgmcu.apb2_fz() : soc().dbgmcu.apb1_fz(), freeze_bit);
    if (frozen_by_debugger_ && running() && !encoder_mode()) cnt_ = counter_now(now);
    halted_at_fs_ = now;
    halted_ = true;
  } else {
    if (frozen_by_debugger_ && running()) origin_fs_ += now - halted_at_fs_;
    halted_ = false;
    frozen_by_debugger_ = false;
  }
}

bool Timer::channel_drives(int ch) const {
  return wiring_.kind != TimerKind::basic && ch >= 0 && ch < kChannels && kCcS.get(channel_byte(ccmr_, ch)) == 0;
}

PinState Timer::channel_output(int ch) const {
  if (!channel_drives(ch)) return {};
  const auto c = static_cast<uint32_t>(ch);
  const bool enabled = is_set(ccer_, kCcerBits * c + kCcE), inverted = is_set(ccer_, kCcerBits * c + kCcP);
  if (wiring_.kind == TimerKind::advanced) {
    // RM0090 table 82: with MOE off (or the core halted with the timer frozen, "as if MOE
    // were reset", RM0090 17.3.20) OSSI chooses between the idle level OISx and no drive.
    if (!moe() || frozen()) {
      if (!is_set(bdtr_, kOssi)) return {};
      return level_of(is_set(cr2_, kOis1 + 2 * c) ? 1.0f : 0.0f);
    }
    if (!enabled) {
      if (!is_set(bdtr_, kOssr)) return {};
      return level_of(inverted ? 1.0f : 0.0f);
    }
  } else if (!enabled) {
    return {};
  }
  float ref = 0;
  const uint32_t mode = kOcM.get(channel_byte(ccmr_, ch));
  const uint32_t ccr = ccr_active_[ch];
  if (mode == kOcPwm1 || mode == kOcPwm2) {
    float duty;
    if (!running()) {
      duty = ccr > cnt_ ? 1.0f : 0.0f;  // a stopped counter holds the comparison
    } else if (kCms.get(cr1_) != 0) {
      duty = arr_active_ == 0 ? 0.0f : static_cast<float>(ccr >= arr_active_ ? 1.0 : double(ccr) / arr_active_);
    } else {
      const double top = static_cast<double>(arr_active_) + 1;
      duty = static_cast<float>(ccr >= top ? 1.0 : static_cast<double>(ccr) / top);
    }
    ref = mode == kOcPwm1 ? duty : 1.0f - duty;
  } else if (mode == kOcForcedActive) {
    ref = 1;
  }
  return level_of(inverted ? 1.0f - ref : ref);
}

void Timer::irq_lines(IrqLines& lines) const {
  const uint32_t raised = sr_ & dier_;
  auto set = [&lines](int irq) {
    if (irq >= 0) lines.set(static_cast<size_t>(irq));
  };
  if (wiring_.kind == TimerKind::advanced) {
    if (is_set(raised, kUif)) set(wiring_.irq_up);
    if (is_set(raised, kBif)) set(wiring_.irq_brk);
    if ((raised & kCcIrqFlags) != 0) set(wiring_.irq_cc);
    if ((raised & kTrgComIrqFlags) != 0) set(wiring_.irq_trg);
  } else if ((raised & kGeneralIrqFlags) != 0) {
    set(wiring_.irq_up);
  }
}

bool Timer::read(uint32_t offset, uint32_t& value) {
  const uint64_t now = soc().now_fs();
  catch_up(now);
  take_captures();
  const bool advanced = wiring_.kind == TimerKind::advanced, basic = wiring_.kind == TimerKind::basic;
  switch (offset) {
    case kCr1: value = cr1_; return true;
    case kCr2: value = cr2_; return true;
    case kDier: value = dier_; return true;
    case kSr: value = sr_; return true;
    case kEgr: value = 0; return true;
    case kCnt: value = counter_now(now); return true;
    case kPsc: value = psc_; return true;
    case kArr: value = arr_; return true;
    default: break;
  }
  if (basic) return false;
  switch (offset) {
    case kSmcr: value = smcr_; return true;
    case kCcmr1: value = ccmr_[0]; return true;
    case kCcmr2: value = ccmr_[1]; return true;
    case kCcer: value = ccer_; return true;
    case kDcr: value = dcr_; return true;
    case kRcr:
      if (!advanced) return false;
      value = rcr_;
      return true;
    case kBdtr:
      if (!advanced) return false;
      value = bdtr_;
      return true;
    default: break;
  }
  if (offset >= kCcr1 && offset < kCcr1 + 4 * kChannels) {
    const int ch = static_cast<int>((offset - kCcr1) / 4);
    value = ccr_[ch];
    // An input channel's CCRx holds its last capture; reading it clears CCxIF.
    if (kCcS.get(channel_byte(ccmr_, ch)) != 0) sr_ &= ~bit(kCc1If + static_cast<uint32_t>(ch));
    return true;
  }
  return false;
}

bool Timer::write(uint32_t offset, uint32_t value, uint32_t lanes) {
  const uint64_t now = soc().now_fs();
  catch_up(now);
  take_captures();
  const bool advanced = wiring_.kind == TimerKind::advanced, basic = wiring_.kind == TimerKind::basic;
  const uint32_t mask = counter_mask();
  switch (offset) {
    case kCr1: {
      const uint32_t count = counter_now(now);
      const bool was_running = running();
      cr1_ = merge_lanes(cr1_, value, lanes);
      if (!was_running && running()) {
        set_counter(count, now);  // the counter starts from where it stood
        if (encoder_mode()) rebase_encoder();
      }
      if (was_running && !running()) cnt_ = count;
      soc().refresh_pins();
      return true;
    }
    case kCr2: cr2_ = merge_lanes(cr2_, value, lanes), soc().refresh_pins(); return true;
    case kDier: dier_ = merge_lanes(dier_, value, lanes); return true;
    case kSr: sr_ &= value | ~lanes; return true;  // rc_w0: a 0 clears, a 1 leaves the flag
    case kEgr: {
      const uint32_t w = value & lanes;
      if (is_set(w, kUg)) update_event(now, true);
      if (advanced && is_set(w, kBg)) {
        bdtr_ &= ~bit(kMoe);
        sr_ |= bit(kBif);
        soc().refresh_pins();
      }
      return true;
    }
    case kCnt: set_counter(merge_lanes(counter_now(now), value, lanes), now); return true;
    case kPsc: psc_ = merge_lanes(psc_, value, lanes) & kPscMask; return true;
    case kArr: {
      arr_ = merge_lanes(arr_, value, lanes) & mask;
      if (!is_set(cr1_, kArpe)) arr_active_ = arr_, soc().refresh_pins();
      return true;
    }
    default: break;
  }
  if (basic) return false;
  switch (offset) {
    case kSmcr: {
      const bool was = encoder_mode();
      smcr_ = merge_lanes(smcr_, value, lanes);
      if (!was && encoder_mode()) rebase_encoder();
      return true;
    }
    // A channel that starts capturing counts the index edges from this write on.
    case kCcmr1: ccmr_[0] = merge_lanes(ccmr_[0], value, lanes), soc().refresh_pins(), take_captures(); return true;
    case kCcmr2: ccmr_[1] = merge_lanes(ccmr_[1], value, lanes), soc().refresh_pins(), take_captures(); return true;
    case kCcer: ccer_ = merge_lanes(ccer_, value, lanes), soc().refresh_pins(), take_captures(); return true;
    case kDcr: dcr_ = merge_lanes(dcr_, value, lanes); return true;
    case kRcr:
      if (!advanced) return false;
      rcr_ = merge_lanes(rcr_, value, lanes) & kRcrMask;
      return true;
    case kBdtr:
      if (!advanced) return false;
      bdtr_ = merge_lanes(bdtr_, value, lanes);
      if (break_active()) bdtr_ &= ~bit(kMoe);  // MOE cannot be set while the break is active
      soc().refresh_pins();
      return true;
    case kDmar:
      soc().finding(Rule::unmodelled, std::string(name()) + ".DMAR: DMA bursts are not modelled");
      return true;
    case kOr:
      if (wiring_.counter_bits != kWordBits) return false;
      or_ = merge_lanes(or_, value, lanes);
      return true;
    default: break;
  }
  if (offset >= kCcr1 && offset < kCcr1 + 4 * kChannels) {
    const int ch = static_cast<int>((offset - kCcr1) / 4);
    if (kCcS.get(channel_byte(ccmr_, ch)) != 0) return true;  // read-only while an input (RM0090 18.4.13)
    ccr_[ch] = merge_lanes(ccr_[ch], value, lanes) & mask;
    if (!is_set(channel_byte(ccmr_, ch), kOcPe)) ccr_active_[ch] = ccr_[ch], soc().refresh_pins();
    return true;
  }
  return false;
}

}  // namespace headkit::stm32emu
