<launch>
  <!-- rviz-free live view of a running graph: OUT/live.png every PERIOD wall seconds (and numbered frames). -->
  <arg name="out" doc="directory for live.png (and frame_NNNNN.png)"/>
  <arg name="period" default="2.0" doc="wall seconds between frames"/>
  <arg name="keep_frames" default="false" doc="also keep every frame as frame_NNNNN.png"/>
  <arg name="world" default="" doc="a world drawn under the map (simulation); empty: the /map alone"/>
  <arg name="pose_frame" default="" doc="empty: the robot from /odom; map: /odom corrected by tf map -> odom"/>
  <node pkg="tb_bringup" type="live_view" name="live_view" output="log">
    <param name="out" value="$(arg out)"/>
    <param name="period" value="$(arg period)"/>
    <param name="keep_frames" value="$(arg keep_frames)"/>
    <param name="world" value="$(arg world)"/>
    <param name="pose_frame" value="$(arg pose_frame)"/>
  </node>
</launch>
