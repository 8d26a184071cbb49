<launch>
  <!-- Track the robot on a saved map (the paper's physical experiment trains on a map built earlier). -->
  <arg name="map" doc="path to the map YAML"/>
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]" doc="[x, y, yaw] in the map frame (or publish /initialpose)"/>
  <arg name="seed" default="0"/>
  <arg name="respawn" default="false" doc="restart SLAM if it dies (it resumes from its last saved pose)"/>
  <include file="$(find tb_slam)/launch/map_server.launch">
    <arg name="map" value="$(arg map)"/>
  </include>
  <include file="$(find tb_slam)/launch/slam.launch">
    <arg name="mode" value="localization"/>
    <arg name="initial_pose" value="$(arg initial_pose)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
</launch>
