// The arbiter's policy in a closed loop (test/kinematic_loop.hpp): it plans on noisy scans (sigma = 0.01 m, the
// TurtleBot3 Gazebo model's), and is judged on the true geometry against the DQN's 0.13 m collision test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <optional>
#include <random>
#include <string>

#include "kinematic_loop.hpp"

using namespace tb_dwa_assist;
using test::KinematicLoop;

namespace {

constexpr double kSigma = 0.01;

struct Outcome {
  double min_lidar = 1e9;   // true distance from the LiDAR to the closest surface, over the run (m)
  double min_body = 1e9;    // true gap between the body disc and the closest surface (m)
  double last_lidar = 0.0;  // true LiDAR distance at the end
  int noisy_hits = 0;       // scans whose closest return read below 0.13 m (what the DQN would call a collision)
  int dwa_steps = 0, recovery_steps = 0, steps = 0;
  std::uint32_t takeovers = 0;
  bool reached = false;

  void observe(const KinematicLoop& loop) {
    last_lidar = loop.lidarDistance();
    min_lidar = std::min(min_lidar, last_lidar);
    min_body = std::min(min_body, loop.bodyGap());
    if (closestReturn(loop.scan()) < test::kCollisionRange) ++noisy_hits;
  }

  std::string str() const {
    return "steps " + std::to_string(steps) + ", DWA steps " + std::to_string(dwa_steps) + ", takeovers " +
           std::to_string(takeovers) + ", recovery steps " + std::to_string(recovery_steps) + ", closest LiDAR " +
           std::to_string(min_lidar) + " m (at the end " + std::to_string(last_lidar) + " m), scans below 0.13 m " +
           std::to_string(noisy_hits);
  }
};

AssistInput inputOf(const KinematicLoop& loop, Point target, bool has_goal, bool drive_home) {
  AssistInput in;
  in.pose = loop.pose();
  in.current = loop.current();
  in.scan = loop.scan();
  in.now = loop.now();
  in.target = target;
  in.has_goal = has_goal;
  in.drive_home = drive_home;
  return in;
}

// The arbiter as dwa_arbiter composes it, behind a DQN that explores at random with the paper's five actions
// (v = 0.15 m/s, w in {1.5, 0.75, 0, -0.75, -1.5}), each held for 1 to 5 steps: an agent at epsilon = 1.
Outcome arbitrated(const Grid& map, Pose2D start, Point goal, int steps, unsigned seed) {
  const ArbiterParams params;
  KinematicLoop loop(test::mazeWorld(), start, kSigma, seed);
  Takeover takeover(params.takeover_distance, params.hand_back);
  AssistController assist(params);
  assist.setMap(map);
  std::mt19937 rng(seed + 1000);
  std::uniform_int_distribution<int> action(0, 4), hold(1, 5);
  Velocity dqn;
  int held = 0;
  Outcome out;
  out.observe(loop);
  for (int k = 0; k < steps; ++k) {
    if (held-- <= 0) {
      dqn = {0.15, 1.5 - 0.75 * action(rng)};
      held = hold(rng) - 1;
    }
    Velocity cmd = dqn;
    const Takeover::Decision d = takeover.update(closestReturn(loop.scan()));
    if (d.dwa) {
      if (d.new_takeover) assist.restartProgress();
      const AssistCommand c = assist.command(inputOf(loop, goal, true, false));
      cmd = c.cmd;
      ++out.dwa_steps;
      if (c.mode == AssistMode::kRecovery) ++out.recovery_steps;
    }
    loop.step(cmd);
    out.observe(loop);
    ++out.steps;
  }
  out.takeovers = takeover.takeovers();
  return out;
}

// The assist controller alone (a takeover that never hands back) for `steps`.
Outcome assisted(test::World world, Pose2D start, Point target, bool has_goal, int steps, unsigned seed) {
  KinematicLoop loop(std::move(world), start, kSigma, seed);
  AssistController assist{ArbiterParams{}};
  Outcome out;
  for (int k = 0; k < steps; ++k) {
    const AssistCommand c = assist.command(inputOf(loop, target, has_goal, false));
    if (c.mode == AssistMode::kRecovery) ++out.recovery_steps;
    loop.step(c.cmd);
    out.observe(loop);
    ++out.steps;
  }
  return out;
}

// A drive home as the node runs it: the controller with drive_home until within home_tolerance, or the timeout.
Outcome driveHome(Pose2D start, unsigned seed, Point* end = nullptr, const ArbiterParams& params = {}) {
  KinematicLoop loop(test::mazeWorld(), start, kSigma, seed);
  AssistController assist(params);
  assist.setMap(test::mazeGrid());
  Outcome out;
  const double t0 = loop.now();
  while (loop.now() - t0 < params.home_timeout) {
    if (std::hypot(loop.pose().x, loop.pose().y) <= params.home_tolerance) {
      out.reached = true;
      break;
    }
    const AssistCommand c = assist.command(inputOf(loop, {0.0, 0.0}, true, true));
    if (c.mode == AssistMode::kRecovery) ++out.recovery_steps;
    loop.step(c.cmd);
    out.observe(loop);
    ++out.steps;
  }
  if (end) *end = {loop.pose().x, loop.pose().y};
  return out;
}

// Each start, with seeds 0 and 1 of the scan noise, drives home without a contact.
template <std::size_t N>
void expectHomeFrom(const Pose2D (&starts)[N]) {
  for (unsigned seed = 0; seed < 2; ++seed) {
    for (const Pose2D& start : starts) {
      const Outcome r = driveHome(start, seed);
      EXPECT_TRUE(r.reached) << "seed " << seed << " from (" << start.x << ", " << start.y << ", " << start.yaw
                             << "): " << r.str();
      EXPECT_GT(r.min_body, 0.0);
    }
  }
}

}  // namespace

TEST(ClosedLoop, BehindTheArbiterAnExploringDqnNeverBringsTheLidarWithinTheCollisionTest) {
  const Grid map = test::mazeGrid();
  const Point goals[] = {{2.7, 1.8}, {0.5, 1.8}};
  for (unsigned seed = 0; seed < 2; ++seed) {
    const Outcome r = arbitrated(map, {0.0, 0.0, 0.0}, goals[seed], 300, seed);
    RecordProperty("explore_seed_" + std::to_string(seed), r.str());
    EXPECT_GE(r.min_lidar, test::kCollisionRange) << r.str();
    EXPECT_GT(r.min_body, 0.0) << r.str();
    EXPECT_GT(r.takeovers, 0u) << r.str();
    EXPECT_LT(r.dwa_steps, r.steps) << "the DWA never handed back: " << r.str();
  }
}

TEST(ClosedLoop, BesideAWallTheAssistKeepsTheLidarClearAndMovesAway) {
  // A wall along x = 0.5; the LiDAR 0.15 m from it (inside the keep-out and the takeover distance): parallel to it,
  // approaching it at 45 degrees, facing it, with its back to it. The target lies along the wall.
  const double wall = 0.5;
  const double yaws[] = {M_PI / 2, M_PI / 4, 0.0, M_PI};
  for (const double yaw : yaws) {
    const Pose2D start{wall - 0.15 - test::kLidarX * std::cos(yaw), 0.0, yaw};
    const Outcome r = assisted(test::wallWorld(wall), start, {wall - 0.4, 3.0}, true, 50, 3);
    EXPECT_GE(r.min_lidar, test::kCollisionRange) << "yaw " << yaw << ": " << r.str();
    EXPECT_GT(r.min_body, 0.0) << "yaw " << yaw;
    // off the wall, farther than the distance the paper's DWA takes over at
    EXPECT_GT(r.last_lidar, ArbiterParams{}.takeover_distance) << "yaw " << yaw << ": " << r.str();
  }
}

TEST(ClosedLoop, DrivesHomeFromTheFarCorridorWithinTheTimeout) {
  // The right corridor's top end (the drive_home rostest's first pose); pressed against the router enclosure after
  // a collision (the LiDAR 0.125 m from it: the DQN's test fired); in the bottom-right corner with the path behind,
  // where turning in place swings the LiDAR into one wall or the other.
  const Pose2D starts[] = {{2.6, 1.9, 0.0}, {2.85 - 0.125, 0.9, M_PI / 2}, {3.08, -0.22, 1.83}};
  for (unsigned seed = 0; seed < 2; ++seed) {
    for (const Pose2D& start : starts) {
      Point end;
      const Outcome r = driveHome(start, seed, &end);
      EXPECT_TRUE(r.reached) << "from (" << start.x << ", " << start.y << ") ended at (" << end.x << ", " << end.y
                             << "): " << r.str();
      EXPECT_LT(std::hypot(end.x, end.y), 0.15);
      EXPECT_GT(r.min_body, 0.0);
    }
  }
}

TEST(ClosedLoop, DrivesHomeFromWhereEpisodesEndAtWallEndsAndBesideTheParkedRobot) {
  // Where drives home timed out in Fig. 6 runs: just past the interior walls' ends, facing along them, and between
  // the parked robot and the wall beside it. Each is a local minimum: every arc toward the path grazes the
  // obstacle, and turning in place swings the LiDAR back in.
  const Pose2D starts[] = {{1.02, 1.37, -0.53}, {0.92, 1.35, -2.08}, {1.18, 1.27, -2.98},
                           {2.34, 0.5, 1.59},   {2.28, 0.45, 3.03},  {1.86, 1.71, -2.39}};
  expectHomeFrom(starts);
}

TEST(ClosedLoop, DrivesHomeOutOfThePocketBetweenTheParkedRobotAndTheTopWall) {
  // Where the last drives home of the Fig. 6 runs failed: above and right of the parked robot, A*'s path west
  // through its 0.395 m gap to the top wall. With the takeover's LiDAR disc (0.15 m) that gap admits only arcs of
  // about 1 cm/s; driving home only the body must stay clear.
  const Pose2D starts[] = {
      {1.643, 2.020, -1.017}, {1.869, 1.835, 2.996}, {1.696, 2.003, -1.229}, {1.768, 2.033, -3.040}};
  expectHomeFrom(starts);
}

TEST(ClosedLoop, FollowingThePathAwayFromHomeIsNotStuck) {
  // From the middle corridor the way home leads up, away from (0, 0), for about 1.3 m before it turns toward it:
  // straight-line progress would call that stuck after 3 s and turn toward free space.
  const Outcome r = driveHome({1.6, 0.2, M_PI / 2}, 0);
  EXPECT_TRUE(r.reached) << r.str();
  EXPECT_EQ(r.recovery_steps, 0) << r.str();
}
