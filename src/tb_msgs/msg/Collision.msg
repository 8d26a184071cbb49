# Contact state of the robot disc after each simulated control period (published every step, so a lockstep client
# can pair it with the scan of the same stamp). When collided, the robot stopped at the contact.
std_msgs/Header header          # stamp: sim time at the end of the period; frame_id: the world frame
bool collided
geometry_msgs/Point contact     # closest point of the geometry that was hit (zero when not collided)
geometry_msgs/Pose2D robot      # ground-truth robot pose at the end of the period
