<launch>
  <!-- rosbag record of the topics a training run is analysed from (tb_bringup.bags reads the bag without ROS). -->
  <arg name="bag" doc="output bag path (.bag); rosbag writes BAG.active until it is closed"/>
  <arg name="topics" default="/scan /odom /cmd_vel /dql/cmd_vel /dwa/state /dwa/candidates /goal /dql/episode_metrics /map /tf /tf_static"/>
  <arg name="launch_prefix" default="" doc="e.g. 'prlimit --fsize=BYTES' (the full-disk test)"/>
  <node pkg="tb_bringup" type="record_bag" name="bag_recorder" args="-O $(arg bag) $(arg topics)" output="log"
        launch-prefix="$(arg launch_prefix)"/>
</launch>
