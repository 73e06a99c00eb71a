// SPDX-License-Identifier: MIT
#include "stm32emu/soc.hpp"
#include "stm32emu/text.hpp"

#include <cstdio>

namespace headkit::stm32emu {
namespace {

constexpr int kPortA = 0, kPortB = 1, kPortC = 2;
constexpr uint32_t k16Bits = 16, k32Bits = 32;
constexpr int kNoIrq = -1;
constexpr int kTimerRefreshRounds = 3;  // pins -> break -> MOE -> pins settles in two
constexpr int kEventRounds = 64;        // events one event triggers at the same instant
constexpr int kDma1Irqs[dma::kStreams] = {kIrqDma1Stream0,     kIrqDma1Stream0 + 1, kIrqDma1Stream0 + 2,
                                          kIrqDma1Stream0 + 3, kIrqDma1Stream0 + 4, kIrqDma1Stream0 + 5,
                                          kIrqDma1Stream0 + 6, kIrqDma1Stream7};
constexpr int kDma2Irqs[dma::kStreams] = {kIrqDma2Stream0,     kIrqDma2Stream0 + 1, kIrqDma2Stream0 + 2,
                                          kIrqDma2Stream0 + 3, kIrqDma2Stream0 + 4, kIrqDma2Stream5,
                                          kIrqDma2Stream5 + 1, kIrqDma2Stream5 + 2};

constexpr int kTim1 = 1, kTim2 = 2, kTim3 = 3, kTim4 = 4, kTim5 = 5, kTim6 = 6, kTim7 = 7, kTim8 = 8;
constexpr int kUsart1 = 1, kUsart2 = 2, kUsart6 = 6;

TimerWiring advanced(int n, int up, int brk, int cc, int trg, uint32_t freeze, Signal c1, Signal c2, Signal c3,
                     Signal bk) {
  return {TimerKind::advanced, n, true, k16Bits, up, brk, cc, trg, freeze, {c1, c2, c3, Signal::none}, bk};
}
TimerWiring general(int n, uint32_t bits, int irq, uint32_t freeze, Signal c1, Signal c2, Signal c3 = Signal::none,
                    Signal c4 = Signal::none) {
  return {TimerKind::general, n, false, bits, irq, kNoIrq, kNoIrq, kNoIrq, freeze, {c1, c2, c3, c4}, Signal::none};
}
TimerWiring basic(int n, int irq, uint32_t freeze) {
  return {TimerKind::basic, n, false, k16Bits, irq, kNoIrq, kNoIrq, kNoIrq, freeze, {}, Signal::none};
}

uint32_t size_mask(uint32_t size) { return size >= 4 ? kAllOnes : (1u << (kByteBits * size)) - 1u; }

}  // namespace

Soc::Soc(const Scenario& s, Memories memories)
    : scenario(s),
      time(kHsi_hz),
      rcc(s),
      flash(s),
      gpio{Gpio(kPortA, kGpioABase, {ClockBus::ahb1, rcc::kGpioAEn}),
           Gpio(kPortB, kGpioABase + kBlockSize, {ClockBus::ahb1, rcc::kGpioBEn}),
           Gpio(kPortC, kGpioABase + 2 * kBlockSize, {ClockBus::ahb1, rcc::kGpioCEn})},
      tim1("TIM1", kTim1Base, {ClockBus::apb2, rcc::kTim1En},
           advanced(kTim1, kIrqTim1Up, kIrqTim1Brk, kIrqTim1Cc, kIrqTim1TrgCom, dbgmcu::kTim1Stop, Signal::tim1_ch1,
                    Signal::tim1_ch2, Signal::tim1_ch3, Signal::tim1_bkin)),
      tim2("TIM2", kTim2Base, {ClockBus::apb1, rcc::kTim2En},
           general(kTim2, k32Bits, kIrqTim2, dbgmcu::kTim2Stop, Signal::tim2_ch1, Signal::tim2_ch2, Signal::tim2_ch3)),
      tim3("TIM3", kTim3Base, {ClockBus::apb1, rcc::kTim3En},
           general(kTim3, k16Bits, kIrqTim3, dbgmcu::kTim3Stop, Signal::tim3_ch1, Signal::tim3_ch2, Signal::none,
                   Signal::tim3_ch4)),
      tim4("TIM4", kTim4Base, {ClockBus::apb1, rcc::kTim4En},
           general(kTim4, k16Bits, kIrqTim4, dbgmcu::kTim4Stop, Signal::tim4_ch1, Signal::tim4_ch2, Signal::tim4_ch3)),
      tim5("TIM5", kTim5Base, {ClockBus::apb1, rcc::kTim5En},
           general(kTim5, k32Bits, kIrqTim5, dbgmcu::kTim5Stop, Signal::none, Signal::none)),
      tim6("TIM6", kTim6Base, {ClockBus::apb1, rcc::kTim6En}, basic(kTim6, kIrqTim6Dac, dbgmcu::kTim6Stop)),
      tim7("TIM7", kTim7Base, {ClockBus::apb1, rcc::kTim7En}, basic(kTim7, kIrqTim7, dbgmcu::kTim7Stop)),
      tim8("TIM8", kTim8Base, {ClockBus::apb2, rcc::kTim8En},
           advanced(kTim8, kIrqTim8Up, kIrqTim8Brk, kIrqTim8Cc, kIrqTim8TrgCom, dbgmcu::kTim8Stop, Signal::tim8_ch1,
                    Signal::tim8_ch2, Signal::tim8_ch3, Signal::tim8_bkin)),
      usart1("USART1", kUsart1Base, {ClockBus::apb2, rcc::kUsart1En},
             {kUsart1, true, kIrqUsart1, Signal::usart1_tx, Signal::usart1_rx, DmaRequest::usart1_rx,
              DmaRequest::usart1_tx}),
      usart2("USART2", kUsart2Base, {ClockBus::apb1, rcc::kUsart2En},
             {kUsart2, false, kIrqUsart2, Signal::usart2_tx, Signal::usart2_rx, DmaRequest::usart2_rx,
              DmaRequest::usart2_tx}),
      usart6("USART6", kUsart6Base, {ClockBus::apb2, rcc::kUsart6En},
             {kUsart6, true, kIrqUsart6, Signal::usart6_tx, Signal::usart6_rx, DmaRequest::usart6_rx,
              DmaRequest::usart6_tx}),
      dma1("DMA1", kDma1Base, {ClockBus::ahb1, rcc::kDma1En}, 1, kDma1Irqs, s.dma_ndtr_zero_at_wrap),
      dma2("DMA2", kDma2Base, {ClockBus::ahb1, rcc::kDma2En}, 2, kDma2Irqs, s.dma_ndtr_zero_at_wrap),
      iwdg(s.lsi_hz, !is_set(s.option_bytes, flash::kWdgSw)),
      dbgmcu(s.revision),
      wiring(s),
      memories_(memories) {
  attach_all();
  iwdg.start_if_hardware(0);
  refresh_pins();
}

void Soc::attach_all() {
  bus_ = {&rcc,  &flash, &pwr,    &gpio[0], &gpio[1], &gpio[2], &tim1, &tim2, &tim3, &tim4, &tim5,  &tim6,
          &tim7, &tim8,  &usart1, &usart2,  &usart6,  &dma1,    &dma2, &iwdg, &scs,  &dwt,  &dbgmcu};
  for (Peripheral* p : bus_) p->attach(this);
  wiring.attach(this);
}

Stamp Soc::stamp() const { return {time.instructions(), time.now_fs(), pc_source ? pc_source() : 0}; }

void Soc::finding(Rule rule, const std::string& text) {
  findings.push_back({rule, text, stamp()});
  if (rule == Rule::unmodelled) request_stop();
}

Peripheral* Soc::find(uint32_t address) const {
  for (Peripheral* p : bus_) {
    if (address >= p->base() && address - p->base() < p->size()) return p;
  }
  return nullptr;
}

bool Soc::is_register_address(uint32_t address) const { return find(address) != nullptr; }

std::string Soc::describe_register(uint32_t address) const {
  const Peripheral* p = find(address);
  if (p == nullptr) return hex(address) + " (no peripheral the emulator models)";
  const char* reg = p->register_name((address & ~3u) - p->base());
  std::string name = p->name();
  if (p == &gpio[0] || p == &gpio[1] || p == &gpio[2])
    name += static_cast<char>('A' + static_cast<const Gpio*>(p)->port());
  return name + "." + (reg != nullptr ? reg : "?") + " (" + hex(address) + ")";
}

uint8_t* Soc::memory(uint32_t address, uint32_t size) const {
  if (address < kFlashSize && size <= kFlashSize - address) return memories_.flash + address;  // the boot alias
  if (in_flash(address) && size <= kFlashBase + kFlashSize - address) return memories_.flash + (address - kFlashBase);
  if (in_sram(address) && size <= kSramBase + kSramSize - address) return memories_.sram + (address - kSramBase);
  if (in_ccm(address) && size <= kCcmBase + kCcmSize - address) return memories_.ccm + (address - kCcmBase);
  return nullptr;
}

BusResult Soc::read(uint32_t address, uint32_t size, uint32_t& value, bool by_dma) {
  Peripheral* p = find(address);
  if (p == nullptr) {
    finding(Rule::unmodelled, std::string(by_dma ? "DMA" : "CPU") + " read of " + describe_register(address));
    value = 0;
    return BusResult::unmodelled;
  }
  if (!rcc.enabled(p->gate())) {
    finding(Rule::clock_off, "read of " + describe_register(address) + " while its RCC clock enable is off (reads 0)");
    value = 0;
    return BusResult::ok;
  }
  // A read through an AHB-APB bridge waits for the writes before it (the bridge keeps order).
  if (in_range(address, kApb1Base, kApb2End)) complete_posted_writes();
  const uint32_t word = address & ~3u;
  uint32_t v = 0;
  if (!p->read(word - p->base(), v)) {
    finding(Rule::unmodelled, std::string(by_dma ? "DMA" : "CPU") + " read of " + describe_register(address) +
                                  ": a register the emulator does not model");
    value = 0;
    return BusResult::unmodelled;
  }
  value = (v >> (kByteBits * (address & 3u))) & size_mask(size);
  return BusResult::ok;
}

BusResult Soc::write(uint32_t address, uint32_t size, uint32_t value, bool by_dma) {
  Peripheral* p = find(address);
  if (p == nullptr) {
    finding(Rule::unmodelled,
            std::string(by_dma ? "DMA" : "CPU") + " write of " + hex(value) + " to " + describe_register(address));
    return BusResult::unmodelled;
  }
  if (!rcc.enabled(p->gate())) {
    finding(Rule::clock_off, "write of " + hex(value) + " to " + describe_register(address) +
                                 " while its RCC clock enable is off (the part ignores it)");
    return BusResult::ok;
  }
  const uint32_t word = address & ~3u, shift = kByteBits * (address & 3u);
  const uint32_t lanes = lane_mask(address & 3u, size), v = (value & size_mask(size)) << shift;
  IrqLines before, after;
  p->irq_lines(before);
  const uint64_t next_before = p->next_event_fs();
  if (!p->write(word - p->base(), v, lanes)) {
    finding(Rule::unmodelled, std::string(by_dma ? "DMA" : "CPU") + " write of " + hex(value) + " to " +
                                  describe_register(address) + ": a register the emulator does not model");
    return BusResult::unmodelled;
  }
  if (writes.size() < write_log_limit) writes.push_back({stamp(), word, v, lanes, by_dma});
  p->irq_lines(after);
  // A flag cleared through an AHB-APB bridge reaches the peripheral some PCLK cycles later.
  const bool apb1 = in_range(word, kApb1Base, kApb1End), apb2 = in_range(word, kApb2Base, kApb2End);
  if ((apb1 || apb2) && !by_dma) {
    const Clocks c = rcc.clocks();
    const uint64_t pclk = apb1 ? c.pclk1_hz : c.pclk2_hz;
    const uint64_t until = now_fs() + fs_of_clocks(scenario.apb_write_latency_pclk, pclk);
    for (int irq = 0; irq < kIrqCount; ++irq) {
      if (before.test(static_cast<size_t>(irq)) && !after.test(static_cast<size_t>(irq))) hold_until_fs_[irq] = until;
    }
  }
  if (after != before || p->next_event_fs() != next_before) request_stop();
  return BusResult::ok;
}

void Soc::complete_posted_writes() { hold_until_fs_.fill(0); }

uint64_t Soc::next_event_fs() const {
  uint64_t next = wiring.next_event_fs();
  for (const Peripheral* p : bus_) {
    const uint64_t t = p->next_event_fs();
    if (t < next) next = t;
  }
  return next;
}

void Soc::run_until(uint64_t now_fs) {
  for (int round = 0; round < kEventRounds; ++round) {
    bool progressed = false;
    if (wiring.next_event_fs() <= now_fs) wiring.run_until(now_fs), progressed = true;
    for (Peripheral* p : bus_) {
      if (p->next_event_fs() <= now_fs) p->run_until(now_fs), progressed = true;
    }
    if (!progressed) return;
  }
}

void Soc::clocks_changed() {
  const Clocks c = rcc.clocks();
  time.set_cpu_hz(c.hclk_hz);
  rcc.check_bus_limits();
  flash.check_latency(c.hclk_hz);
  request_stop();
}

IrqLines Soc::irq_lines() const {
  IrqLines lines;
  for (const Peripheral* p : bus_) p->irq_lines(lines);
  const uint64_t now = now_fs();
  for (int irq = 0; irq < kIrqCount; ++irq) {
    if (hold_until_fs_[irq] > now) lines.set(static_cast<size_t>(irq));
  }
  return lines;
}

Signal Soc::routed_signal(PinId p) const {
  const PinConfig c = pin_config(p);
  if (c.mode != PinMode::alternate) return Signal::none;
  return alternate_function(p, c.af).function.signal;
}

std::optional<PinState> Soc::af_drive(PinId, Signal s) const {
  auto timer_channel = [](const Timer& t, int ch) -> std::optional<PinState> {
    if (!t.channel_drives(ch)) return std::nullopt;
    const PinState out = t.channel_output(ch);
    if (!out.driven) return std::nullopt;
    return out;
  };
  auto tx = [](const Usart& u) -> std::optional<PinState> {
    if (!u.transmitter_on()) return std::nullopt;
    return PinState{PinLevel::high, 1, true};  // idle high; the bytes themselves are not drawn on the pin
  };
  switch (s) {
    case Signal::tim1_ch1: return timer_channel(tim1, 0);
    case Signal::tim1_ch2: return timer_channel(tim1, 1);
    case Signal::tim1_ch3: return timer_channel(tim1, 2);
    case Signal::tim8_ch1: return timer_channel(tim8, 0);
    case Signal::tim8_ch2: return timer_channel(tim8, 1);
    case Signal::tim8_ch3: return timer_channel(tim8, 2);
    case Signal::tim2_ch1: return timer_channel(tim2, 0);
    case Signal::tim2_ch2: return timer_channel(tim2, 1);
    case Signal::tim3_ch1: return timer_channel(tim3, 0);
    case Signal::tim3_ch2: return timer_channel(tim3, 1);
    case Signal::tim4_ch1: return timer_channel(tim4, 0);
    case Signal::tim4_ch2: return timer_channel(tim4, 1);
    case Signal::usart1_tx: return tx(usart1);
    case Signal::usart2_tx: return tx(usart2);
    case Signal::usart6_tx: return tx(usart6);
    default: return std::nullopt;
  }
}

PinState Soc::resolve(PinId p) const {
  const PinConfig c = pin_config(p);
  const ExternalPin ext = wiring.external(p);
  auto undriven = [&]() -> PinState {
    if (ext.drive >= 0) return {ext.drive != 0 ? PinLevel::high : PinLevel::low, ext.drive != 0 ? 1.0f : 0.0f, false};
    const uint8_t kPullUp = 1, kPullDown = 2;
    if (c.pull == kPullUp || (c.pull != kPullDown && ext.pull > 0)) return {PinLevel::high, 1, false};
    if (c.pull == kPullDown || ext.pull < 0) return {PinLevel::low, 0, false};
    return {};
  };
  switch (c.mode) {
    case PinMode::output: {
      const bool high = gpio[static_cast<size_t>(p.port)].output_bit(p.pin);
      if (c.open_drain && high) return undriven();
      return {high ? PinLevel::high : PinLevel::low, high ? 1.0f : 0.0f, true};
    }
    case PinMode::alternate: {
      const auto d = af_drive(p, routed_signal(p));
      if (!d || (c.open_drain && d->level == PinLevel::high)) return undriven();
      return *d;
    }
    default: return undriven();
  }
}

void Soc::refresh_pins() {
  bool changed = false;
  for (int round = 0; round < kTimerRefreshRounds; ++round) {
    for (int port = 0; port < kPortCount; ++port) {
      for (int pin = 0; pin < kPinsPerPort; ++pin) {
        const PinState s = resolve({port, pin});
        if (s == gpio[static_cast<size_t>(port)].state(pin)) continue;
        gpio[static_cast<size_t>(port)].set_state(pin, s);
        pin_levels.push_back({stamp(), {port, pin}, s});
        changed = true;
      }
    }
    // The break input acts in hardware: a pin change can take MOE away, which moves pins.
    const bool moe1 = tim1.evaluate_break(), moe8 = tim8.evaluate_break();
    if (!moe1 && !moe8) break;
  }
  if (changed) wiring.pins_changed(now_fs(), stamp());
}

int Soc::input_level(Signal s) const {
  if (s == Signal::none) return 0;
  for (int port = 0; port < kPortCount; ++port) {
    for (int pin = 0; pin < kPinsPerPort; ++pin) {
      if (routed_signal({port, pin}) != s) continue;
      const PinState st = gpio[static_cast<size_t>(port)].state(pin);
      return st.level == PinLevel::high || (st.level == PinLevel::pwm && st.duty >= 0.5f) ? 1 : 0;
    }
  }
  return 0;
}

void Soc::usart_sent(const Usart& u, uint8_t byte) {
  if (routed(u.wiring().tx, HeadWiring::kMcuTx)) wiring.mcu_transmitted(byte, u.baud());
}

Usart* Soc::usart_listening_on(PinId rx_pin) {
  Usart* candidates[] = {&usart1, &usart2, &usart6};
  for (Usart* u : candidates) {
    if (routed(u->wiring().rx, rx_pin) && rcc.enabled(u->gate())) return u;
  }
  return nullptr;
}

const Usart* Soc::usart_at(uint32_t dr_address) const {
  const Usart* candidates[] = {&usart1, &usart2, &usart6};
  for (const Usart* u : candidates) {
    if (u->dr_address() == dr_address) return u;
  }
  return nullptr;
}

void Soc::dma_request(DmaRequest r) {
  if (rcc.enabled(dma1.gate())) dma1.request(r);
  if (rcc.enabled(dma2.gate())) dma2.request(r);
}

bool Soc::dma_request_active(DmaRequest r) const {
  switch (r) {
    case DmaRequest::usart1_rx: return usart1.rx_request();
    case DmaRequest::usart1_tx: return usart1.tx_request();
    case DmaRequest::usart2_rx: return usart2.rx_request();
    case DmaRequest::usart2_tx: return usart2.tx_request();
    case DmaRequest::usart6_rx: return usart6.rx_request();
    case DmaRequest::usart6_tx: return usart6.tx_request();
    default: return false;
  }
}

std::optional<int64_t> Soc::encoder_position(const Timer& t) {
  return wiring.encoder_position(t.wiring().ch_signal[0], t.wiring().ch_signal[1], now_fs());
}

std::optional<IndexEdges> Soc::index_edges(const Timer& t, Signal capture) {
  return wiring.index_edges(capture, t.wiring().ch_signal[0], t.wiring().ch_signal[1], now_fs());
}

void Soc::sample_inputs() {
  wiring.advance(now_fs());
  if (wiring.take_inputs_changed()) refresh_pins();
}

Timer* Soc::timer_by_number(int n) {
  Timer* all[] = {&tim1, &tim2, &tim3, &tim4, &tim5, &tim6, &tim7, &tim8};
  for (Timer* t : all) {
    if (t->wiring().number == n) return t;
  }
  return nullptr;
}

void Soc::system_reset(ResetCause cause) {
  for (Peripheral* p : bus_) p->reset();
  // The internal reset also pulls NRST low, so PINRSTF joins the cause's flag (RM0090 7.1.2).
  const uint32_t flag = cause == ResetCause::watchdog ? reset_flag::kIwdg : reset_flag::kSoftware;
  rcc.set_reset_flags(flag | reset_flag::kPin);
  iwdg.set_hardware_start(flash.hardware_watchdog());
  time.set_cpu_hz(kHsi_hz);
  complete_posted_writes();
  iwdg.start_if_hardware(now_fs());
  refresh_pins();
}

void Soc::set_halted(bool halted) {
  halted_ = halted;
  Timer* all[] = {&tim1, &tim2, &tim3, &tim4, &tim5, &tim6, &tim7, &tim8};
  for (Timer* t : all) t->set_halted(halted);
  iwdg.set_halted(halted, is_set(dbgmcu.apb1_fz(), dbgmcu::kIwdgStop));
  refresh_pins();
}

void Soc::clear_logs() {
  writes.clear();
  pin_configs.clear();
  pin_levels.clear();
}

}  // namespace headkit::stm32emu
