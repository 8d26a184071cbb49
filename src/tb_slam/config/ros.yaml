# ROS-side parameters of slam_node (slam_gmapping's names and TurtleBot3's values): the defaults of
# tb_slam.config.SlamNodeConfig, where slam.launch loads them (test_slam_node_config checks that they agree).
map_update_interval: 2.0       # s (sim time) between /map publications
transform_publish_period: 0.05 # s: map -> odom at 20 Hz
tf_delay: 0.05                 # s: map -> odom is dated this far ahead, as GMapping does
tf_timeout: 0.5                # s (wall) to wait for odom -> base_footprint at a scan's time
unknown_cells: free            # free | occupied: what -1 cells become in map_binary (the DWA's 0/1 grid)
