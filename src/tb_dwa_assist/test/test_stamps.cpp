#include <gtest/gtest.h>

#include "tb_dwa_assist/stamps.hpp"

using namespace tb_dwa_assist;

TEST(Stamps, OlderStampsAreLateUnlessTheClockWentBack) {
  constexpr std::int64_t s = 1'000'000'000;
  EXPECT_EQ(stampOrder(5 * s, std::nullopt, 5 * s), StampOrder::kNew);  // the first one
  EXPECT_EQ(stampOrder(5 * s, 5 * s, 5 * s), StampOrder::kNew);         // the same instant again
  EXPECT_EQ(stampOrder(6 * s, 5 * s, 6 * s), StampOrder::kNew);
  EXPECT_EQ(stampOrder(4 * s, 5 * s, 5 * s), StampOrder::kLate);        // out of order on its connection
  EXPECT_EQ(stampOrder(4 * s, 5 * s, 4 * s), StampOrder::kLate);        // the clock 1 s behind the last: still late
  EXPECT_EQ(stampOrder(s / 5, 40 * s, s / 5), StampOrder::kClockBack);  // a restarted simulator
}
