<launch>
  <!-- rosbag record of the topics a training run is analysed from (tb_bringup.bags reads the bag without ROS). -->
  <arg name="bag" doc="output bag path (.bag); rosbag writes BAG.active until it is closed"/>
  <arg name="topics" default="/scan /odom /cmd_vel /dql/cmd_vel /dql/step /dwa/state /dwa/candidates /goal /dql/episode_metrics /map /tf /tf_static /battery_state /diagnostics /slam/entropy /e_stop /teleop/cmd_vel /rosout"
       doc="what a robot run is looked at with afterwards: sensors, both commands, the arbiter, SLAM, battery, logs"/>
  <arg name="lz4" default="false" doc="true: LZ4 chunks (rosbag record --lz4; a 3-episode training bag: 747 kB to 425 kB)"/>
  <arg name="split_size" default="0" doc="MB: a new file every this many (BAG_0.bag, BAG_1.bag, ...; the analysis reads them as BAG); 0: one file"/>
  <arg name="split_duration" default="" doc="a new file every this long (e.g. 10m; rosbag's --duration), instead of split_size"/>
  <arg name="launch_prefix" default="" doc="e.g. 'prlimit --fsize=BYTES' (the full-disk test)"/>
  <arg name="compression" value="$(eval '--lz4' if str(arg('lz4')).lower() == 'true' else '')"/>
  <arg name="split" value="$(eval ('--split --duration=' + str(arg('split_duration'))) if arg('split_duration') else (('--split --size=%d' % int(arg('split_size'))) if int(arg('split_size')) > 0 else ''))"/>
  <node pkg="tb_bringup" type="record_bag" name="bag_recorder" args="-O $(arg bag) $(arg compression) $(arg split) $(arg topics)"
        output="log" launch-prefix="$(arg launch_prefix)"/>
</launch>
