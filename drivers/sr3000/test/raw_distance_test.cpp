// The raw distance word: full scale at the wrap distance, two low bits without range.
#include <gtest/gtest.h>

#include "drivers/sr3000/raw_distance.hpp"

using namespace robot::drivers::sr3000;

TEST(Sr3000RawDistance, WrapDistanceFollowsTheModulationFrequency) {
  EXPECT_NEAR(wrap_distance_m(20e6), 7.4948, 1e-4);  // Mesa's "7.5 m"
  EXPECT_NEAR(wrap_distance_m(40e6), 3.7474, 1e-4);
  EXPECT_NEAR(wrap_distance_m(19e6), 7.8893, 1e-4);
  EXPECT_EQ(modulation_code(20e6), robot::drivers::sr3000::mesa::MF_20MHz);
  EXPECT_EQ(modulation_code(30e6), robot::drivers::sr3000::mesa::MF_30MHz);
  EXPECT_FALSE(modulation_code(25e6).has_value());
}

TEST(Sr3000RawDistance, LowBitsCarryNoRange) {
  // Every word of one 14-bit step decodes to the same range, at the middle of the step.
  const double r = raw_to_range_m(0x8000, 20e6);
  for (std::uint16_t low = 0; low < 4; ++low) EXPECT_DOUBLE_EQ(raw_to_range_m(static_cast<std::uint16_t>(0x8000 | low), 20e6), r);
  EXPECT_NEAR(r, wrap_distance_m(20e6) * (0x8000 + 2) / 65536.0, 1e-12);
  EXPECT_LT(raw_to_range_m(0xFFFF, 20e6), wrap_distance_m(20e6));
  EXPECT_GT(raw_to_range_m(0xFFFF, 20e6), wrap_distance_m(20e6) * 0.9999);
  EXPECT_NE(raw_to_range_m(0x8004, 20e6), r);  // the next step is another range
}

TEST(Sr3000RawDistance, IntegrationTimeCodes) {
  EXPECT_EQ(integration_code(10.0), 49);
  EXPECT_DOUBLE_EQ(integration_ms(49), 10.0);
  EXPECT_EQ(integration_code(0.0), 0);
  EXPECT_EQ(integration_code(100.0), 255);
}
