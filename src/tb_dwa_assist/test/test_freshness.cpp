#include <gtest/gtest.h>

#include "tb_dwa_assist/freshness.hpp"

using namespace tb_dwa_assist;

namespace {

// Every message just in, map -> odom on /tf.
SensorAges allFresh() {
  SensorAges a;
  a.scan = a.odom = 0.1;
  a.scan_wall = a.odom_wall = 0.1;
  a.map_odom_wall = 0.1;
  return a;
}

}  // namespace

TEST(Freshness, RecentSensorsAreUsable) { EXPECT_FALSE(staleReason(allFresh(), ArbiterParams{}).has_value()); }

TEST(Freshness, AMissingOrOldScanOrOdometryIsNamedScanFirst) {
  const ArbiterParams p;  // sensor_timeout 0.5 s
  SensorAges a = allFresh();
  a.scan.reset();
  a.odom.reset();
  EXPECT_EQ(staleReason(a, p), "no /scan younger than 0.500000 s");
  a.scan = 0.6;
  EXPECT_EQ(staleReason(a, p), "no /scan younger than 0.500000 s");
  a.scan = 0.5;  // at the timeout still usable
  EXPECT_EQ(staleReason(a, p), "no /odom younger than 0.500000 s");
  a.odom = 0.7;
  EXPECT_EQ(staleReason(a, p), "no /odom younger than 0.500000 s");
  a.odom = 0.2;
  EXPECT_FALSE(staleReason(a, p).has_value());
}

TEST(Freshness, WallTimeArrivalsCountOnARobotOnly) {
  ArbiterParams p;  // wall_timeout 1 s
  SensorAges a = allFresh();
  a.odom_wall = 3.0;  // young stamps from a clock that stopped
  EXPECT_FALSE(staleReason(a, p).has_value()) << "in lockstep the wait for the answering scan decides";
  p.sync_to_clock = false;
  EXPECT_EQ(staleReason(a, p), "no /scan and /odom received for 1.000000 s (wall)");
  a.odom_wall = 0.1;
  a.scan_wall = 1.5;
  EXPECT_EQ(staleReason(a, p), "no /scan and /odom received for 1.000000 s (wall)");
  a.scan_wall = 0.9;
  EXPECT_FALSE(staleReason(a, p).has_value());
}

TEST(Freshness, ALostSlamCorrectionStopsUnlessStaticOrNeverSeen) {
  ArbiterParams p;
  p.map_frame = "world";
  SensorAges a = allFresh();
  a.map_odom_wall = 2.0;
  EXPECT_EQ(staleReason(a, p), "no tf world -> odom for 1.000000 s (wall): is SLAM running?");
  a.map_odom_static = true;  // world_map_server's transform is latched once
  EXPECT_FALSE(staleReason(a, p).has_value());
  a.map_odom_static = false;
  a.map_odom_wall.reset();  // no map frame at all: the pose comes from odometry alone
  EXPECT_FALSE(staleReason(a, p).has_value());
}

TEST(ClockSkew, TheMedianArrivalAgeOverTheWindow) {
  ClockSkew skew(5, 3);
  skew.add(0.72);
  skew.add(0.71);
  EXPECT_FALSE(skew.estimate().has_value());  // too few scans to say
  skew.add(-0.4);                             // now() lagging for one scan: not a skew
  ASSERT_TRUE(skew.estimate().has_value());
  EXPECT_DOUBLE_EQ(*skew.estimate(), 0.71);
  for (double age : {0.8, 0.8, 0.8, 0.8, 0.9}) skew.add(age);
  EXPECT_DOUBLE_EQ(*skew.estimate(), 0.8);  // the window moved on
  skew.reset();
  EXPECT_FALSE(skew.estimate().has_value());
}

TEST(ClockSkew, ARobotIsNotDrivenBeforeTheSkewIsMeasured) {
  ArbiterParams p;
  p.sync_to_clock = false;
  SensorAges a = allFresh();
  a.skew_pending = true;
  EXPECT_EQ(staleReason(a, p), "measuring the clock skew to the /scan stamps (the first scans)");
  a.scan.reset();  // a missing sensor is said first
  EXPECT_EQ(staleReason(a, p), "no /scan younger than 0.500000 s");
}

TEST(ClockSkew, BeyondTheSensorTimeoutEitherWayTheArbiterRefusesAndSaysWhy) {
  const ArbiterParams p;
  SensorAges ages = allFresh();
  ages.skew = 0.3;
  EXPECT_FALSE(staleReason(ages, p).has_value());  // a warning, not a stop
  ages.skew = 0.62;
  const auto ahead = staleReason(ages, p);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NE(ahead->find("clock skew: this computer's clock is 0.62 s ahead of the /scan stamps"), std::string::npos)
      << *ahead;
  EXPECT_NE(ahead->find("chrony"), std::string::npos);
  ages.skew = -0.7;  // old data would look fresh
  const auto behind = staleReason(ages, p);
  ASSERT_TRUE(behind.has_value());
  EXPECT_NE(behind->find("0.70 s behind"), std::string::npos) << *behind;
}
