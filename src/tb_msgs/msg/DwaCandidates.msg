# The arcs the DWA scored for one command (published whenever the DWA plans: takeover or drive home).
std_msgs/Header header        # stamp: the scan the plan answered; frame_id: the map frame
geometry_msgs/Pose2D start    # base_footprint in the map frame, where every arc starts
float32 horizon               # s each arc is simulated for
float32[] v                   # m/s of each sampled arc
float32[] w                   # rad/s of each sampled arc
bool[] admissible             # false: the robot could not stop before contact on that arc
int32 best                    # index of the chosen arc, -1 when none was admissible
geometry_msgs/Point target    # the look-ahead point the heading term aimed at
