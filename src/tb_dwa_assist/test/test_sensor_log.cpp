#include <gtest/gtest.h>

#include <cstdint>

#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/hold.hpp"
#include "tb_dwa_assist/sensor_log.hpp"

using namespace tb_dwa_assist;

namespace {
constexpr std::int64_t kSecond = 1'000'000'000;
}  // namespace

TEST(SensorLog, AgesComeFromTheStampsAndTheArrivals) {
  SensorLog log(false, 0.5);
  EXPECT_EQ(log.stale(10 * kSecond, 100.0, ArbiterParams{}), "no /scan younger than 0.500000 s");
  EXPECT_EQ(log.scan(10 * kSecond, 10 * kSecond, 100.0).order, StampOrder::kNew);
  EXPECT_FALSE(log.odomOfScan());  // the odometry of the scan's instant has not come
  log.odom(10 * kSecond, 100.1);
  EXPECT_TRUE(log.odomOfScan());
  const SensorAges a = log.ages(10 * kSecond + kSecond / 5, 100.5);
  EXPECT_NEAR(*a.scan, 0.2, 1e-9);
  EXPECT_NEAR(*a.odom, 0.2, 1e-9);
  EXPECT_NEAR(a.scan_wall, 0.5, 1e-9);
  EXPECT_NEAR(a.odom_wall, 0.4, 1e-9);
  EXPECT_FALSE(a.map_odom_wall.has_value());
  EXPECT_FALSE(a.skew.has_value());  // lockstep: the stamps are the simulator's clock
  EXPECT_FALSE(log.stale(10 * kSecond + kSecond / 5, 100.5, ArbiterParams{}).has_value());
  EXPECT_EQ(log.stale(0, 100.5, ArbiterParams{}), "no /clock yet (use_sim_time is set)");
  log.mapToOdom(true, 100.2);
  log.mapToOdom(false, 100.3);  // once static, always static
  EXPECT_TRUE(log.ages(10 * kSecond, 100.5).map_odom_static);
  EXPECT_NEAR(*log.ages(10 * kSecond, 100.5).map_odom_wall, 0.2, 1e-9);
}

TEST(SensorLog, LateScansAreDroppedAndARestartedClockStartsOver) {
  SensorLog log(true, 0.5);
  log.scan(20 * kSecond, 20 * kSecond, 1.0);
  log.odom(20 * kSecond, 1.0);
  EXPECT_EQ(log.scan(19 * kSecond, 20 * kSecond, 1.1).order, StampOrder::kLate);
  EXPECT_EQ(*log.scanStamp(), 20 * kSecond);  // the late one is not kept
  const SensorLog::ScanArrival back = log.scan(kSecond, kSecond, 2.0);
  EXPECT_EQ(back.order, StampOrder::kClockBack);
  EXPECT_TRUE(back.drop_odom);  // from the old clock
  EXPECT_EQ(*log.scanStamp(), kSecond);
  EXPECT_FALSE(log.odomOfScan());
  EXPECT_TRUE(log.ages(kSecond, 2.0).skew_pending);  // the old clock's ages are forgotten
}

TEST(SensorLog, ASkewIsMeasuredOnARobotAndWarnedAboutEveryThirtySeconds) {
  SensorLog log(true, 0.5);
  const std::int64_t skew = 3 * kSecond / 10;  // this clock 0.3 s ahead
  int warnings = 0;
  double wall = 0.0;
  for (int i = 0; i < 200; ++i, wall += 0.2) {  // 40 s at 5 Hz
    const std::int64_t stamp = (i + 1) * kSecond / 5;
    if (log.scan(stamp, stamp + skew, wall).warning) ++warnings;
  }
  EXPECT_EQ(warnings, 2);  // at the 5th scan, and 30 s later
  EXPECT_NEAR(*log.ages(0, wall).skew, 0.3, 1e-6);
  SensorLog far(true, 0.5);  // beyond the sensor timeout it is a stop reason, not a warning
  bool warned = false;
  for (int i = 0; i < 10; ++i) warned |= far.scan(i * kSecond, i * kSecond + kSecond, i).warning.has_value();
  EXPECT_FALSE(warned);
  EXPECT_NE(far.stale(10 * kSecond, 10.0, ArbiterParams{})->find("clock skew"), std::string::npos);
}

TEST(ChangeGate, ReportsEachChangeAndOtherwiseOncePerPeriod) {
  ChangeGate gate(1.0);
  EXPECT_TRUE(gate.due(0, "ok", 0.0));
  EXPECT_FALSE(gate.due(0, "ok", 0.5));
  EXPECT_TRUE(gate.due(2, "stopping", 0.6));
  EXPECT_TRUE(gate.due(2, "stopping: other", 0.7));
  EXPECT_FALSE(gate.due(2, "stopping: other", 1.6));
  EXPECT_TRUE(gate.due(2, "stopping: other", 1.7));
}

TEST(PersonInputs, TellTheNodeWhatChangedAndGiveTheOverrides) {
  PersonInputs person;
  EXPECT_FALSE(person.estop(false));  // not a change
  EXPECT_TRUE(person.estop(true));
  EXPECT_FALSE(person.estop(true));
  EXPECT_TRUE(person.at(0.0).estop);
  EXPECT_TRUE(person.estop(false));
  EXPECT_TRUE(person.teleop({0.1, 0.0}, 5.0));   // the first
  EXPECT_FALSE(person.teleop({0.2, 0.0}, 6.0));  // not the first
  const Overrides o = person.at(7.5);
  EXPECT_NEAR(o.teleop->v, 0.2, 1e-12);
  EXPECT_NEAR(o.teleop_age, 1.5, 1e-12);
  EXPECT_TRUE(holdOf(o, 2.0).has_value());
  EXPECT_FALSE(holdOf(person.at(8.5), 2.0).has_value());  // 2.5 s after the last command
}

TEST(DriveClock, HeldTimeIsNotTheDrives) {
  DriveClock clock(100.0, 50.0);
  DriveClock::Elapsed t = clock.step(101.0, 51.0, false);
  EXPECT_NEAR(t.sim, 1.0, 1e-12);
  EXPECT_NEAR(t.wall, 1.0, 1e-12);
  clock.step(104.0, 55.0, true);  // held for 3 s (sim), 4 s (wall)
  t = clock.step(105.0, 56.0, false);
  EXPECT_NEAR(t.sim, 2.0, 1e-12);
  EXPECT_NEAR(t.wall, 2.0, 1e-12);
}
