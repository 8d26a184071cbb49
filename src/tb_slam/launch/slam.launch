<launch>
  <!-- slam_node alone, for any robot or simulator that provides /scan and tf odom -> base_footprint. -->
  <arg name="mode" default="mapping" doc="mapping: build a map (GMapping); localization: track the pose on the map served on /map"/>
  <arg name="config" default="$(find tb_slam)/config/slam.yaml" doc="filter parameters (ours or slam_gmapping's names)"/>
  <arg name="particles" default="" doc="override the particle count (empty: from config)"/>
  <arg name="seed" default="0" doc="seed of the filter's RNG"/>
  <arg name="scan_topic" default="scan"/>
  <arg name="base_frame" default="base_footprint"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="map_frame" default="map"/>
  <arg name="unknown_cells" default="free" doc="free | occupied: unknown cells in map_binary (the DWA's 0/1 grid)"/>
  <arg name="initial_pose" default="[0.0, 0.0, 0.0]" doc="localization: start pose [x, y, yaw] in the map frame"/>
  <arg name="respawn" default="false" doc="restart the node if it dies (localization resumes from its last saved pose)"/>
  <arg name="launch_prefix" default="" doc="e.g. 'gdb -ex run --args', or a delay as the localization test uses"/>
  <node pkg="tb_slam" type="slam_node" name="slam" output="screen" respawn="$(arg respawn)" respawn_delay="1"
        launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)" ns="slam"/>
    <rosparam command="load" file="$(find tb_slam)/config/ros.yaml"/>
    <param if="$(eval arg('particles') != '')" name="slam/particles" value="$(arg particles)" type="int"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="unknown_cells" value="$(arg unknown_cells)"/>
    <rosparam param="initial_pose" subst_value="true">$(arg initial_pose)</rosparam>
    <!-- written by the node every 2 s in localization; a respawn (not a new launch) resumes from it -->
    <rosparam param="saved_pose">[]</rosparam>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>
</launch>
