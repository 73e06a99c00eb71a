// SPDX-License-Identifier: MIT
#include "head_board.hpp"

#include "registers.hpp"

namespace headkit::stm32 {
namespace {

constexpr uint32_t kPwmHz = 20000;
constexpr uint32_t kPwmTop = kApb2TimerHz / kPwmHz - 1;  // 8399
constexpr size_t kRxSize = 512, kTxSize = 1024;
uint8_t g_rx[kRxSize];
uint8_t g_tx[kTxSize];
volatile uint32_t g_periods = 0;

void pin_mode(char port, int pin, uint32_t mode, uint32_t alternate = 0) {
  Gpio& g = gpio(port);
  g.moder = (g.moder & ~(3u << (2 * pin))) | (mode << (2 * pin));
  g.ospeedr |= 3u << (2 * pin);
  if (mode == 2) {
    volatile uint32_t& afr = g.afr[pin / 8];
    afr = (afr & ~(0xFu << (4 * (pin % 8)))) | (alternate << (4 * (pin % 8)));
  }
}

void encoder_timer(Timer& t) {
  t.smcr = 3u;                                        // encoder mode 3: count on both edges of both inputs (x4)
  t.ccmr1 = 1u | (1u << 8) | (3u << 4) | (3u << 12);  // CC1S = TI1, CC2S = TI2, input filter
  t.ccer = 0;
  t.arr = 0xFFFFFFFFu;  // TIM2 counts 32 bits; TIM3/4 take 0xFFFF of it
  t.cnt = 0;
  t.cr1 = 1u;
}

Timer& encoder(int axis) { return axis == 0 ? tim2() : axis == 1 ? tim3() : tim4(); }

}  // namespace

void HeadBoard::init(uint32_t loop_rate_hz) {
  rcc().ahb1enr |= (1u << 0) | (1u << 1) | (1u << 2) | (1u << 21);              // GPIOA, B, C, DMA1
  rcc().apb1enr |= (1u << 0) | (1u << 1) | (1u << 2) | (1u << 4) | (1u << 17);  // TIM2,3,4,6, USART2
  rcc().apb2enr |= 1u << 0;                                                     // TIM1

  // Bridges: PWM on TIM1 CH1-3, direction and enable on port B, all off to start.
  const int pwm_pins[] = {8, 9, 10}, control_pins[] = {0, 1, 2, 12, 13, 14};
  for (int pin : pwm_pins) pin_mode('A', pin, 2, 1);
  for (int pin : control_pins) pin_mode('B', pin, 1);
  gpio('B').bsrr = (1u << (12 + 16)) | (1u << (13 + 16)) | (1u << (14 + 16));
  Timer& pwm = tim1();
  pwm.psc = 0;
  pwm.arr = kPwmTop;
  pwm.ccmr1 = (6u << 4) | (1u << 3) | (6u << 12) | (1u << 11);  // PWM mode 1, preload
  pwm.ccmr2 = (6u << 4) | (1u << 3);
  pwm.ccer = 1u | (1u << 4) | (1u << 8);
  pwm.ccr[0] = pwm.ccr[1] = pwm.ccr[2] = 0;
  pwm.bdtr = 1u << 15;  // main output enable (advanced timer)
  pwm.cr1 = 1u | (1u << 7);

  // Encoders.
  pin_mode('A', 0, 2, 1), pin_mode('A', 1, 2, 1);
  pin_mode('A', 6, 2, 2), pin_mode('A', 7, 2, 2);
  pin_mode('B', 6, 2, 2), pin_mode('B', 7, 2, 2);
  encoder_timer(tim2());
  encoder_timer(tim3());
  encoder_timer(tim4());

  // E-stop: PC13 input with pull-up.
  pin_mode('C', 13, 0);
  gpio('C').pupdr = (gpio('C').pupdr & ~(3u << 26)) | (1u << 26);

  // USART2 at 921600: 42 MHz / (16 * 45.5625) = 921,811 baud (+0.02 %).
  pin_mode('A', 2, 2, 7), pin_mode('A', 3, 2, 7);
  Usart& u = usart2();
  u.brr = (45u << 4) | 9u;
  u.cr3 = (1u << 6) | (1u << 7);               // DMA receive and transmit
  u.cr1 = (1u << 13) | (1u << 3) | (1u << 2);  // enable, TX, RX
  DmaStream& rx = dma1().stream[5];
  rx.par = reinterpret_cast<uint32_t>(&u.dr);
  rx.m0ar = reinterpret_cast<uint32_t>(g_rx);
  rx.ndtr = kRxSize;
  rx.cr = (4u << 25) | (1u << 10) | (1u << 8) | 1u;  // channel 4, memory increment, circular, on
  DmaStream& tx = dma1().stream[6];
  tx.par = reinterpret_cast<uint32_t>(&u.dr);
  tx.cr = (4u << 25) | (1u << 10) | (1u << 6);  // channel 4, memory increment, memory -> peripheral

  // The cycle counter for profiling.
  demcr() |= 1u << 24;
  dwt().cyccnt = 0;
  dwt().ctrl |= 1u;

  // The control tick.
  Timer& tick = tim6();
  tick.psc = 0;
  tick.arr = kApb1TimerHz / loop_rate_hz - 1;
  tick.dier = 1u;
  tick.cr1 = 1u;
  nvic_iser(kTim6Irq / 32) = 1u << (kTim6Irq % 32);

  // The independent watchdog: LSI 32 kHz / 32 = 1 kHz, 50 counts = 50 ms.
  iwdg().kr = 0x5555u;
  iwdg().pr = 3u;
  iwdg().rlr = 50u;
  iwdg().kr = 0xCCCCu;
}

uint32_t HeadBoard::periods() const { return g_periods; }

size_t HeadBoard::receive(uint8_t* out, size_t capacity) {
  const size_t write = kRxSize - dma1().stream[5].ndtr;
  size_t n = 0;
  while (rx_read_ != write && n < capacity) {
    out[n++] = g_rx[rx_read_];
    rx_read_ = (rx_read_ + 1) % kRxSize;
  }
  return n;
}

uint32_t HeadBoard::profile_ns() {
  // 168 cycles per us: ns = cycles * 125 / 21.
  return static_cast<uint32_t>(uint64_t{dwt().cyccnt} * 125u / 21u);
}

int32_t HeadBoard::encoder_counts(int axis) {
  if (axis == 0) return static_cast<int32_t>(tim2().cnt);
  // TIM3/TIM4 count 16 bits: extend by the signed step since the last read (< 32768
  // counts a tick, far beyond any motor).
  const auto raw = static_cast<uint16_t>(encoder(axis).cnt);
  counts_[axis] += static_cast<int16_t>(static_cast<uint16_t>(raw - last_raw_[axis]));
  last_raw_[axis] = raw;
  return counts_[axis];
}

void HeadBoard::set_bridge(int axis, firmware::Bridge mode, float duty) {
  const uint32_t enable_pin = 12u + static_cast<uint32_t>(axis), dir_pin = static_cast<uint32_t>(axis);
  if (mode != firmware::Bridge::drive) {
    // The PWM held low; with the bridge enabled that is both low-side switches on (the
    // winding shorted: braking), with it disabled every switch open (coasting).
    tim1().ccr[axis] = 0;
    gpio('B').bsrr = mode == firmware::Bridge::brake ? 1u << enable_pin : 1u << (enable_pin + 16);
    return;
  }
  const float magnitude = duty < 0 ? -duty : duty;
  const float clamped = magnitude > 1.0f ? 1.0f : magnitude;
  gpio('B').bsrr = duty < 0 ? (1u << (dir_pin + 16)) : (1u << dir_pin);
  tim1().ccr[axis] = static_cast<uint32_t>(clamped * static_cast<float>(kPwmTop));
  gpio('B').bsrr = 1u << enable_pin;
}

void HeadBoard::serial_write(const uint8_t* bytes, size_t size) {
  for (size_t i = 0; i < size; ++i) {
    if (tx_head_ - tx_tail_ >= kTxSize) {
      ++tx_dropped_;
      continue;
    }
    g_tx[tx_head_ % kTxSize] = bytes[i];
    ++tx_head_;
  }
  start_tx();
}

void HeadBoard::start_tx() {
  DmaStream& tx = dma1().stream[6];
  if (tx.cr & 1u) return;  // still sending; the next call continues
  tx_tail_ += tx_in_flight_;
  tx_in_flight_ = 0;
  if (tx_tail_ == tx_head_) return;
  const uint32_t start = tx_tail_ % kTxSize;
  const uint32_t contiguous = tx_head_ - tx_tail_ < kTxSize - start ? tx_head_ - tx_tail_ : kTxSize - start;
  dma1().hifcr = 0x3Du << 16;  // clear stream 6's flags
  tx.m0ar = reinterpret_cast<uint32_t>(&g_tx[start]);
  tx.ndtr = contiguous;
  tx_in_flight_ = contiguous;
  tx.cr |= 1u;
}

void HeadBoard::kick_watchdog() {
  iwdg().kr = 0xAAAAu;
  start_tx();  // once a tick, also keep the transmit ring moving
}

bool HeadBoard::estop_input() { return (gpio('C').idr & (1u << 13)) == 0; }

}  // namespace headkit::stm32

extern "C" void headkit_tim6_handler() {
  headkit::stm32::tim6().sr = 0;
  headkit::stm32::g_periods = headkit::stm32::g_periods + 1;
}
