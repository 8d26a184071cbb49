# What the DWA arbiter did with one DQN command (published once per /cmd_vel it sends).
std_msgs/Header header
string controller             # dqn, dwa, recovery, stop, drive_home
float64 closest_obstacle      # m, from the latest scan (range_max when nothing is seen)
geometry_msgs/Twist dqn_cmd   # what the DQN asked for
geometry_msgs/Twist cmd       # what went out on /cmd_vel
uint32 takeovers              # DQN -> DWA switches so far
uint32 dwa_steps              # commands the DWA produced so far
uint32 dqn_steps              # commands passed through so far
string reason                 # why: e.g. "closest 0.15 <= 0.17", "no scan for 0.8 s"
