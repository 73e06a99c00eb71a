// The head controller image for mps2-an386 under QEMU: the firmware core, exactly as on a
// real board, with the three gearmotor plants inside the image standing in for the
// motors (the board model has none). SysTick interrupts at the loop rate; UART0 receives
// by interrupt; between ticks the core sleeps (WFI), so QEMU's -icount clock follows real
// time while idle and a host session over `-serial pty` sees a head running in real time.
#include "board.hpp"
#include "headkit/firmware/head_controller.hpp"
#include "headkit/plant/gearmotor_plant.hpp"

namespace {

using namespace headkit;

class QemuHead final : public firmware::Board {
 public:
  QemuHead()
      : plants_{plant::GearmotorPlant(firmware::altitude_drive()), plant::GearmotorPlant(firmware::azimuth_drive()),
                plant::GearmotorPlant(firmware::azimuth_drive())} {}

  void advance_plants(float dt_s) {
    for (int i = 0; i < 3; ++i) plants_[i].step(dt_s, enabled_[i], duty_[i]);
  }

  uint32_t now_us() override { return static_cast<uint32_t>(board::ticks_now() / 25u); }
  uint32_t profile_ns() override { return static_cast<uint32_t>(board::ticks_now() * 40u); }
  int32_t encoder_counts(int axis) override { return plants_[axis].encoder_counts(); }
  void set_motor(int axis, bool enabled, float duty) override {
    enabled_[axis] = enabled;
    duty_[axis] = duty;
  }
  void serial_write(const uint8_t* bytes, size_t size) override {
    for (size_t i = 0; i < size; ++i) {
      if (!board::uart_try_write(bytes[i])) ++tx_dropped_;
    }
  }
  void kick_watchdog() override {}  // the board model has no watchdog worth arming
  bool estop_input() override { return false; }

 private:
  plant::GearmotorPlant plants_[3];
  bool enabled_[3] = {};
  float duty_[3] = {};
  uint32_t tx_dropped_ = 0;
};

}  // namespace

int main() {
  static QemuHead head;
  static firmware::HeadController core(head, firmware::default_head_config("qemu-an386"));
  const uint32_t rate = core.config().loop_rate_hz;
  const float dt = 1.0f / static_cast<float>(rate);
  board::uart_rx_interrupt_enable();
  board::periodic_start(rate);
  uint32_t done = board::periods();
  for (;;) {
    uint8_t byte;
    while (board::uart_read(byte)) core.on_byte(byte);
    const uint32_t due = board::periods();
    if (due == done) {
      board::wait_for_interrupt();
      continue;
    }
    // Late ticks run back to back; a whole period is never skipped.
    done = done + 1;
    head.advance_plants(dt);
    core.tick();
  }
}
