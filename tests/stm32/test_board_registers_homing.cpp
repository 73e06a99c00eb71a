// SPDX-License-Identifier: MIT
// The homing inputs on the fake register file (pins.hpp, HeadBoard::index_latch and
// home_switch): each encoder timer's index channel set up as an input capture of the same
// counter (CCnS = 01 on TIn, filtered, rising edge, enabled) with its flags cleared; the
// latch counts every capture (CCnIF, cleared by reading CCRn) and an overcapture (CCnOF) as
// one more edge, and extends a 16-bit capture to the 32-bit count exactly as the encoder's
// own count is extended, across wraps, over seeded random motion; a home switch reads
// covered only while its line is low.
#include <gtest/gtest.h>

#include <random>

#include "board_registers_fixture.hpp"
#include "head_board.hpp"
#include "pins.hpp"
#include "registers/tim.hpp"
#include "seeded_rng.hpp"

namespace headkit::stm32::test {
namespace {

constexpr uint32_t kTimerBase[3] = {kTim2Base, kTim3Base, kTim4Base};
uint32_t tim(int axis, size_t offset) { return kTimerBase[axis] + static_cast<uint32_t>(offset); }

class Stm32BoardHoming : public Stm32BoardRegisters {
 protected:
  void SetUp() override {
    Stm32BoardRegisters::SetUp();
    board.init();
    board.start_ticks(10000);
    // Reading CCRn clears CCnIF (RM0090 18.4.5); SR's capture flags are rc_w0.
    for (int axis = 0; axis < 3; ++axis) {
      const unsigned ch = pins::kIndexChannel[axis];
      file().on_read(tim(axis, offsetof(Timer, ccr) + size_t{4} * (ch - 1)), [axis, ch](uint32_t stored) {
        file().preset(tim(axis, offsetof(Timer, sr)),
                      file().stored(tim(axis, offsetof(Timer, sr))) & ~tim::sr::ccif(ch));
        return stored;
      });
    }
  }
  // An index edge at the counter's present value: CCRn latches it, CCnIF (or CCnOF if set).
  void index_edge(int axis) {
    const unsigned ch = pins::kIndexChannel[axis];
    const uint32_t sr = file().stored(tim(axis, offsetof(Timer, sr)));
    file().preset(tim(axis, offsetof(Timer, ccr) + size_t{4} * (ch - 1)),
                  file().stored(tim(axis, offsetof(Timer, cnt))));
    file().preset(tim(axis, offsetof(Timer, sr)),
                  sr | tim::sr::ccif(ch) | ((sr & tim::sr::ccif(ch)) != 0 ? tim::sr::ccof(ch) : 0));
  }
  HeadBoard board;
};

TEST_F(Stm32BoardHoming, EachIndexIsAnInputCaptureOfItsEncodersTimerOnTheRisingEdge) {
  for (int axis = 0; axis < 3; ++axis) {
    const unsigned ch = pins::kIndexChannel[axis];
    const uint32_t ccmr2 = file().stored(tim(axis, offsetof(Timer, ccmr2)));
    const unsigned shift = ch == 3 ? 0 : 8;
    EXPECT_EQ((ccmr2 >> shift) & 3u, 1u) << "CC" << ch << "S = 01: IC" << ch << " on TI" << ch;
    EXPECT_EQ((ccmr2 >> (shift + 4)) & 0xFu, 3u) << "the encoder's filter, 8 samples";
    const uint32_t ccer = file().stored(tim(axis, offsetof(Timer, ccer)));
    EXPECT_NE(ccer & tim::ccer::cce(ch), 0u) << "capture enabled";
    EXPECT_EQ(ccer & tim::ccer::ccp(ch), 0u) << "rising edge";
    EXPECT_EQ(file().stored(tim(axis, offsetof(Timer, smcr))) & 7u, 3u) << "the counter still an x4 encoder";
  }
}

TEST_F(Stm32BoardHoming, TheLatchCountsEveryEdgeOverCapturesIncludedAndExtendsTheCountAcrossWraps) {
  auto rng = headkit::test::make_rng(1414);
  for (int axis = 0; axis < 3; ++axis) {
    int64_t position = 0;  // the true count since boot
    uint32_t edges = 0, overcaptures = 0;
    int32_t latched = 0;
    for (int step = 0; step < 3000; ++step) {
      // A tick's motion (< 32768 counts), its wrap in the 16-bit timers included.
      position += std::uniform_int_distribution<int>(-3000, 3000)(rng);
      const uint32_t raw = axis == 0 ? static_cast<uint32_t>(position) : static_cast<uint32_t>(position) & 0xFFFFu;
      file().preset(tim(axis, offsetof(Timer, cnt)), raw);
      ASSERT_EQ(board.encoder_counts(axis), static_cast<int32_t>(position));
      const int captures = std::uniform_int_distribution<int>(0, 10)(rng) < 8 ? 0 : rng() % 3 == 0 ? 2 : 1;
      for (int c = 0; c < captures; ++c) index_edge(axis);
      if (captures > 0) latched = static_cast<int32_t>(position);
      edges += static_cast<uint32_t>(captures);
      overcaptures += captures == 2;
      const firmware::Board::IndexLatch l = board.index_latch(axis);
      ASSERT_EQ(l.edges, edges) << "axis " << axis << " step " << step;
      ASSERT_EQ(l.counts, latched) << "axis " << axis << " step " << step;
    }
    EXPECT_EQ(board.index_overcaptures(axis), overcaptures);
    EXPECT_GT(overcaptures, 0u);
  }
}

TEST_F(Stm32BoardHoming, AHomeSwitchReadsCoveredOnlyWhileItsLineIsLow) {
  for (int axis = 0; axis < 3; ++axis) {
    const Pin p = pins::kHomeSwitch[axis];
    model->set_input(p.port, p.number, true);  // pulled up: open contact, or a broken wire
    EXPECT_FALSE(board.home_switch(axis));
    model->set_input(p.port, p.number, false);
    EXPECT_TRUE(board.home_switch(axis));
    model->set_input(p.port, p.number, true);
  }
  EXPECT_FALSE(board.home_switch(3));
  EXPECT_EQ(board.index_latch(-1).edges, 0u);
}

}  // namespace
}  // namespace headkit::stm32::test
