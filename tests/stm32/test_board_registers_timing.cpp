// SPDX-License-Identifier: MIT
// The board's clocks of time on the fake register file: profile_ns() across the cycle
// counter's 2^32 wrap (the old scaling gave a false 204 ms every 25.6 s), exact over random
// steps; the tick interrupt's flag cleared with a read-back before it returns; the e-stop
// seen from the line and from TIM8's latched break.
#include <gtest/gtest.h>

#include <random>

#include "board_registers_fixture.hpp"
#include "head_board.hpp"
#include "pins.hpp"
#include "registers/cortex_m4.hpp"
#include "registers/tim.hpp"
#include "seeded_rng.hpp"
#include "stack_guard.hpp"

namespace headkit::stm32::test {
namespace {

constexpr uint32_t kCyccnt = kDwtBase + offsetof(Dwt, cyccnt);
constexpr uint32_t kTim6Sr = kTim6Base + offsetof(Timer, sr);

class Stm32BoardTiming : public Stm32BoardRegisters {
 protected:
  void SetUp() override {
    Stm32BoardRegisters::SetUp();
    board.init();
    board.start_ticks(10000);
  }
  HeadBoard board;
};

TEST_F(Stm32BoardTiming, ProfileNsStepsExactlyAcrossTheCycleCountersWrap) {
  file().preset(kCyccnt, 0xFFFFFFFFu - 1000);
  const uint32_t before = board.profile_ns();
  file().preset(kCyccnt, 167);  // 1168 cycles later, past the wrap
  const uint32_t after = board.profile_ns();
  // 1168 cycles = 6952.4 ns: the difference of the exact ns at the two cycle totals.
  const uint64_t t1 = 0xFFFFFFFFu - 1000, t2 = t1 + 1168;
  EXPECT_EQ(after - before, static_cast<uint32_t>(t2 * 125 / 21 - t1 * 125 / 21));
  EXPECT_NEAR(static_cast<double>(after - before), 6952.4, 1.0);
}

TEST_F(Stm32BoardTiming, ProfileNsIsTheExactSumOfRandomStepsOverManyWraps) {
  auto rng = headkit::test::make_rng(1303);
  std::uniform_int_distribution<uint32_t> small(0, 200000), large(0, 0xFFFFFFFFu);
  std::uniform_int_distribution<int> which(0, 49);
  uint64_t cycles = 0;
  uint32_t cyccnt = 0;
  file().preset(kCyccnt, cyccnt);
  const uint32_t start = board.profile_ns();
  for (int i = 0; i < 100000; ++i) {
    const uint32_t step = which(rng) == 0 ? large(rng) : small(rng);
    cycles += step;
    cyccnt += step;
    file().preset(kCyccnt, cyccnt);
    const uint32_t ns = board.profile_ns() - start;
    ASSERT_EQ(ns, static_cast<uint32_t>(cycles * 125 / 21)) << "step " << i;
  }
  EXPECT_GT(cycles, uint64_t{1} << 36);
}

TEST_F(Stm32BoardTiming, TheTickClearsItsFlagAndReadsItBackBeforeReturning) {
  file().preset(kTim6Sr, tim::sr::uif);
  file().clear_log();
  const uint32_t before = board.periods();
  headkit_tim6_handler();
  EXPECT_EQ(board.periods(), before + 1);
  EXPECT_EQ(file().stored(kTim6Sr) & tim::sr::uif, 0u);
  const auto& log = file().log();
  ASSERT_GE(log.size(), 2u);
  EXPECT_TRUE(log[0].write && log[0].address == kTim6Sr);
  EXPECT_TRUE(!log[1].write && log[1].address == kTim6Sr);  // the read-back, next
  // The test pin shows the tick's parity.
  EXPECT_EQ(model->output(pins::kTickTest.port, pins::kTickTest.number), (board.periods() & 1u) != 0);
}

TEST_F(Stm32BoardTiming, TheEstopIsTheLineOrABreakLatchedUntilAControlTickHasSeenIt) {
  EXPECT_FALSE(board.estop_input());
  model->set_input(pins::kEstop.port, pins::kEstop.number, true);
  EXPECT_TRUE(board.estop_input());
  model->set_input(pins::kEstop.port, pins::kEstop.number, false);
  EXPECT_FALSE(board.estop_input());
  // A short opening between two polls: TIM8 latched its break. A command's check between
  // ticks sees it, and so does the next control tick.
  file().preset(kTim8Base + offsetof(Timer, sr), tim::sr::bif);
  EXPECT_TRUE(board.estop_input());  // a command's check
  board.set_control_time(100);
  EXPECT_TRUE(board.estop_input());  // the tick
  board.set_control_time(200);
  EXPECT_FALSE(board.estop_input());  // seen by a tick: over
  // Latched during a tick: the tick and the next one see it.
  file().preset(kTim8Base + offsetof(Timer, sr), tim::sr::bif);
  board.set_control_time(300);
  EXPECT_TRUE(board.estop_input());
  board.set_control_time(400);
  EXPECT_TRUE(board.estop_input());
  board.set_control_time(500);
  EXPECT_FALSE(board.estop_input());
}

TEST_F(Stm32BoardTiming, TheStackHighWaterMarkCountsThePaintLeftAboveTheGuard) {
  const StackRegion stack = stack_region();
  const size_t words = static_cast<size_t>(stack.top - stack.bottom);
  const size_t guard_words = kStackGuardBytes / sizeof(uint32_t);
  paint_stack(stack.bottom + guard_words, stack.top);
  EXPECT_EQ(board.stack_unused_bytes(), (words - guard_words) * sizeof(uint32_t));
  // The stack grows down: a use reaching 100 words below the top leaves the rest painted.
  for (uint32_t* p = stack.top - 100; p < stack.top; ++p) *p = 0;
  EXPECT_EQ(board.stack_unused_bytes(), (words - guard_words - 100) * sizeof(uint32_t));
  stack.bottom[guard_words] = 1;  // the word just above the guard: an overflow's last warning
  EXPECT_EQ(board.stack_unused_bytes(), 0u);
}

}  // namespace
}  // namespace headkit::stm32::test
