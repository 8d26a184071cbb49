# The arcs the DWA scored for one command (published whenever the DWA plans: takeover or drive home).
std_msgs/Header header        # stamp: the scan the plan answered; frame_id: the map frame
geometry_msgs/Pose2D start    # base_footprint in the map frame, where every arc starts
float32 horizon               # s each arc is simulated for
float32[] v                   # m/s of each sampled arc
float32[] w                   # rad/s of each sampled arc
bool[] admissible             # false: the robot could not stop before contact on that arc
float32[] heading             # each arc's terms of G before weighting, in [0, 1] (as Nav2's DWB critic scores)
float32[] clearance
float32[] velocity
float32[] score               # G = c1 (c2 heading + c3 clearance + c4 velocity), each term normalised over the
                              # admissible arcs; 0 for an arc that is not admissible
int32 best                    # index of the chosen arc, -1 when none was admissible
geometry_msgs/Point target    # the look-ahead point the heading term aimed at
