# What the DWA arbiter did with one DQN command (published once per /cmd_vel it sends).
std_msgs/Header header
uint8 DQN=0                   # the DQN's command passed through
uint8 DWA=1                   # the DWA's plan (a takeover: the closest return within the takeover distance)
uint8 RECOVERY=2              # the DWA side backing out of the clearance or turning toward free space
uint8 ROTATE=3                # driving home: turning in place toward the path first
uint8 DRIVE_HOME=4            # driving home between episodes (the reason says plan, recovery or rotate)
uint8 STOP=5                  # nothing driven: a sensor, SLAM's map -> odom or a usable command is missing
uint8 HELD=6                  # a person holds the robot (e_stop, or teleop/cmd_vel driving): the DQN's step did not run
uint8 controller              # one of the above
float64 closest_obstacle      # m, from the latest scan (range_max when nothing is seen)
geometry_msgs/Twist dqn_cmd   # what the DQN asked for
geometry_msgs/Twist cmd       # what went out on /cmd_vel
uint32 takeovers              # DQN -> DWA switches so far
uint32 dwa_steps              # commands the DWA produced so far
uint32 dqn_steps              # commands passed through so far
string reason                 # why: e.g. "closest 0.15 <= 0.17", "no scan for 0.8 s"
