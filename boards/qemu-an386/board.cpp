// SPDX-License-Identifier: MIT
#include "board.hpp"

#include "semihosting.hpp"

namespace headkit::board {
namespace {

struct CmsdkUart {
  volatile uint32_t data;
  volatile uint32_t state;  // bit 0 TX full, bit 1 RX full
  volatile uint32_t ctrl;   // bit 0 TX enable, bit 1 RX enable
  volatile uint32_t intstatus;
  volatile uint32_t bauddiv;
};
CmsdkUart& uart0() { return *reinterpret_cast<CmsdkUart*>(0x40004000u); }

struct SysTick {
  volatile uint32_t csr, rvr, cvr, calib;
};
SysTick& systick() { return *reinterpret_cast<SysTick*>(0xE000E010u); }

// The FPGA block's free-running COUNTER: with PRESCALE 0 it counts at the 25 MHz system
// clock, and QEMU computes it from its virtual clock on every read. Counting SysTick wraps
// instead lost whole periods whenever the emulator ran a wrap late and merged it with the
// next one (a busy UART did that): the board clock then fell behind real time by up to a
// fifth, and time-stamped setpoints landed ever later.
struct FpgaIo {
  volatile uint32_t led0, dbgctrl, button, reserved, clk1hz, clk100hz, counter, prescale, pscntr;
};
FpgaIo& fpgaio() { return *reinterpret_cast<FpgaIo*>(0x40028000u); }
uint32_t g_counter_last = 0;
uint64_t g_counter_high = 0;

volatile uint32_t g_systick_wraps = 0;
uint32_t g_systick_reload = 0x00FFFFFFu;

volatile uint8_t g_rx_ring[1024];
volatile uint32_t g_rx_head = 0, g_rx_tail = 0, g_rx_overruns = 0;

void drain_uart_rx() {
  while (uart0().state & 2u) {
    const uint8_t b = static_cast<uint8_t>(uart0().data);
    const uint32_t head = g_rx_head;
    if (head - g_rx_tail < sizeof g_rx_ring) {
      g_rx_ring[head % sizeof g_rx_ring] = b;
      g_rx_head = head + 1;
    } else {
      g_rx_overruns = g_rx_overruns + 1;
    }
  }
}

}  // namespace

void uart_init() {
  uart0().bauddiv = 16;
  uart0().ctrl = 0x3;
}

void uart_write(char c) {
  while (uart0().state & 1u) {
  }
  uart0().data = static_cast<uint8_t>(c);
}

void uart_write(const char* s) {
  while (*s) uart_write(*s++);
}

void uart_write_dec(int64_t v) {
  char buf[24];
  int n = 0;
  uint64_t u = v < 0 ? uint64_t(0) - uint64_t(v) : uint64_t(v);
  do {
    buf[n++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u != 0);
  if (v < 0) uart_write('-');
  while (n > 0) uart_write(buf[--n]);
}

void uart_write_hex(uint64_t v, int digits) {
  for (int i = digits - 1; i >= 0; --i) uart_write("0123456789abcdef"[(v >> (4 * i)) & 0xF]);
}

void ticks_start() {
  fpgaio().prescale = 0;
  g_systick_wraps = 0;
  g_systick_reload = 0x00FFFFFFu;
  systick().rvr = 0x00FFFFFFu;
  systick().cvr = 0;
  systick().csr = 0x7;  // enable, interrupt, processor clock
  // The counter reads 0 until its first reload; a start taken then would be a whole
  // period off.
  while (systick().cvr == 0) {
  }
}

uint64_t ticks_now() {
  // Extended to 64 bits here; called at least every millisecond, far inside the
  // counter's 171 s wrap. Called from the main loop only (never from an interrupt).
  const uint32_t count = fpgaio().counter;
  if (count < g_counter_last) g_counter_high += uint64_t{1} << 32;
  g_counter_last = count;
  return g_counter_high | count;
}

void periodic_start(uint32_t hz) {
  fpgaio().prescale = 0;
  g_systick_wraps = 0;
  g_systick_reload = kSysTickHz / hz - 1;
  systick().rvr = g_systick_reload;
  systick().cvr = 0;
  systick().csr = 0x7;
}

uint32_t periods() { return g_systick_wraps; }

void uart_rx_interrupt_enable() {
  uart0().ctrl = 0x3u | 0x8u;  // TX, RX, RX interrupt
  volatile uint32_t& nvic_iser0 = *reinterpret_cast<volatile uint32_t*>(0xE000E100u);
  nvic_iser0 = 1u;  // IRQ 0: UART0 RX
}

bool uart_read(uint8_t& byte) {
  if (g_rx_tail == g_rx_head) {  // nothing queued: pick up a byte the interrupt missed
    __asm__ volatile("cpsid i" ::: "memory");
    drain_uart_rx();
    __asm__ volatile("cpsie i" ::: "memory");
  }
  const uint32_t tail = g_rx_tail;
  if (tail == g_rx_head) return false;
  byte = g_rx_ring[tail % sizeof g_rx_ring];
  g_rx_tail = tail + 1;
  return true;
}

uint32_t uart_rx_overruns() { return g_rx_overruns; }

bool uart_write_now(uint8_t byte) {
  if (uart0().state & 1u) return false;
  uart0().data = byte;
  return true;
}

bool uart_try_write(uint8_t byte) {
  for (int spins = 0; uart0().state & 1u; ++spins) {
    if (spins > 10000) return false;
  }
  uart0().data = byte;
  return true;
}

[[noreturn]] void exit(int status) {
  // SYS_EXIT_EXTENDED (0x20) with {ADP_Stopped_ApplicationExit, status}.
  const uint32_t block[2] = {0x20026u, static_cast<uint32_t>(status)};
  semihosting::call(0x20, block);
  for (;;) {
  }
}

extern "C" void headkit_systick_handler() { g_systick_wraps = g_systick_wraps + 1; }

extern "C" void headkit_uart0_rx_handler() {
  // Clear first, then drain: a byte landing after the drain raises the interrupt again
  // instead of sitting unseen in the data register (which would stall the link, since the
  // UART takes no new byte while it holds one).
  uart0().intstatus = 2u;
  drain_uart_rx();
}

}  // namespace headkit::board
