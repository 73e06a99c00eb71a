// SPDX-License-Identifier: MIT
// The STM32F405 on its board: every peripheral model, the memories, the emulated time and
// the head's wiring, tied together. The Soc is the bus (an access is routed to the model
// at its address, or reported: a register the emulator does not model, reserved space, a
// peripheral whose clock is off), resolves what every pin does after each change (the
// output, the alternate function's signal, the outside world), routes the signals between
// models (USART <-> DMA, TIM8 <-> the break pin, encoder timers <-> the plants), holds the
// IRQ lines (with the AHB-APB bridge's write latency: an interrupt flag cleared by a write
// still in flight is still set), and keeps the logs the checks read. A plain value: the
// machine copies it for a snapshot. Called only from the machine's thread.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "stm32emu/datasheet.hpp"
#include "stm32emu/debug_units.hpp"
#include "stm32emu/dma.hpp"
#include "stm32emu/emulated_time.hpp"
#include "stm32emu/findings.hpp"
#include "stm32emu/flash_interface.hpp"
#include "stm32emu/gpio.hpp"
#include "stm32emu/head_wiring.hpp"
#include "stm32emu/iwdg.hpp"
#include "stm32emu/pwr.hpp"
#include "stm32emu/rcc.hpp"
#include "stm32emu/scenario.hpp"
#include "stm32emu/system_control.hpp"
#include "stm32emu/timer.hpp"
#include "stm32emu/usart.hpp"

namespace headkit::stm32emu {

enum class BusResult : uint8_t { ok, unmodelled, reserved };
enum class ResetCause : uint8_t { none, watchdog, software };

struct Memories {
  uint8_t* flash;
  uint8_t* sram;
  uint8_t* ccm;
};

class Soc {
 public:
  Soc(const Scenario& scenario, Memories memories);
  // A copy (a snapshot) points at the memories and models of the original until it is
  // attached: call attach_all() on the copy that runs.
  Soc(const Soc&) = default;
  Soc& operator=(const Soc&) = default;
  void attach_all();

  Scenario scenario;
  EmulatedTime time;
  Rcc rcc;
  FlashInterface flash;
  Pwr pwr;
  std::array<Gpio, kPortCount> gpio;
  Timer tim1, tim2, tim3, tim4, tim5, tim6, tim7, tim8;
  Usart usart1, usart2, usart6;
  Dma dma1, dma2;
  Iwdg iwdg;
  SystemControl scs;
  Dwt dwt;
  Dbgmcu dbgmcu;
  HeadWiring wiring;

  // The CPU's program counter of the access in progress (the machine supplies it).
  std::function<uint32_t()> pc_source;
  Stamp stamp() const;
  uint64_t now_fs() const { return time.now_fs(); }
  void finding(Rule rule, const std::string& text);
  // A model changed what the machine must look at before the next instruction (a clock
  // switch, an interrupt line or an event moved): the machine stops the run at the next
  // instruction boundary and re-evaluates.
  void request_stop() { stop_requested_ = true; }
  bool take_stop_request() {
    const bool r = stop_requested_;
    stop_requested_ = false;
    return r;
  }

  // The bus, as the CPU (by_dma false) or a DMA controller sees it. Sizes 1, 2, 4.
  BusResult read(uint32_t address, uint32_t size, uint32_t& value, bool by_dma);
  BusResult write(uint32_t address, uint32_t size, uint32_t value, bool by_dma);
  // SRAM, CCM or flash bytes at an address, nullptr outside them.
  uint8_t* memory(uint32_t address, uint32_t size) const;  // the bytes are the machine's, not the Soc's
  std::string describe_register(uint32_t address) const;   // "TIM8.BDTR (0x40010444)"
  bool is_register_address(uint32_t address) const;        // inside a modelled block
  // A DSB, or a read through the bridge: every posted write has reached its peripheral.
  void complete_posted_writes();

  // Time.
  uint64_t next_event_fs() const;
  void run_until(uint64_t now_fs);
  void clocks_changed();
  IrqLines irq_lines() const;

  // Pins and the signals routed through them.
  void refresh_pins();
  PinState pin(PinId p) const { return gpio[static_cast<size_t>(p.port)].state(p.pin); }
  PinConfig pin_config(PinId p) const { return gpio[static_cast<size_t>(p.port)].config(p.pin); }
  Signal routed_signal(PinId p) const;
  bool routed(Signal s, PinId p) const { return routed_signal(p) == s; }
  // The level (0 or 1) of the pin an input signal is routed from; 0 if none (the part's
  // alternate function input then reads low).
  int input_level(Signal s) const;
  void usart_sent(const Usart& u, uint8_t byte);
  Usart* usart_listening_on(PinId rx_pin);
  void dma_request(DmaRequest r);
  bool dma_request_active(DmaRequest r) const;
  std::optional<int64_t> encoder_position(const Timer& t);
  std::optional<IndexEdges> index_edges(const Timer& t, Signal capture);
  // The plants advanced to now and the pins they drive (the home switches) resolved again
  // if they changed: what a read of an input data register sees.
  void sample_inputs();
  Timer* timer_by_number(int n);
  const Usart* usart_at(uint32_t dr_address) const;

  // Resets and the debugger.
  void request_reset(ResetCause cause) {
    if (pending_reset_ == ResetCause::none) pending_reset_ = cause;
    request_stop();
  }
  ResetCause take_reset_request() {
    const ResetCause c = pending_reset_;
    pending_reset_ = ResetCause::none;
    return c;
  }
  void system_reset(ResetCause cause);
  void set_halted(bool halted);
  bool halted() const { return halted_; }
  // Set by a test to raise TIM6's updates itself (Scenario::external_tick).
  bool external_tick() const { return scenario.external_tick; }

  // The logs.
  std::vector<Finding> findings;
  std::vector<RegisterWrite> writes;
  std::vector<PinConfigEvent> pin_configs;
  std::vector<PinLevelEvent> pin_levels;
  static constexpr size_t kWriteLogLimit = size_t{1} << 20;
  size_t write_log_limit = kWriteLogLimit;
  void clear_logs();

 private:
  Peripheral* find(uint32_t address) const;
  PinState resolve(PinId p) const;
  std::optional<PinState> af_drive(PinId p, Signal s) const;

  Memories memories_;
  std::vector<Peripheral*> bus_;
  std::array<uint64_t, kIrqCount> hold_until_fs_{};
  bool stop_requested_ = false;
  ResetCause pending_reset_ = ResetCause::none;
  bool halted_ = false;
};

}  // namespace headkit::stm32emu
