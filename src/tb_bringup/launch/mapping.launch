<launch>
  <!-- Build a map in simulation: the simulator with odometry and LiDAR noise, SLAM, and a scripted explorer.
       Save the result with: rosrun tb_slam map_saver -f ~/maze -->
  <arg name="world" default="maze_physical"/>
  <arg name="noise" default="stress" doc="none | gazebo | lds01 | stress (LiDAR range noise, wheel slip; docs/method.md)"/>
  <arg name="seed" default="0"/>
  <arg name="real_time_factor" default="1.0" doc="sim seconds per wall second"/>
  <arg name="tour" default="maze_loop" doc="scripted exploration path (tb_stage_sim/driver.py TOURS)"/>
  <arg name="explore" default="true" doc="false: no explorer (drive with teleop on /cmd_vel instead)"/>
  <arg name="particles" default=""/>
  <arg name="save" default="" doc="base name: save the map there once the tour is done (empty: do not save)"/>
  <arg name="exit_when_done" default="true" doc="shut the launch down when the tour ends (or once the map is saved)"/>
  <include file="$(find tb_stage_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mode" value="realtime"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <include file="$(find tb_slam)/launch/slam.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="particles" value="$(arg particles)"/>
  </include>
  <node if="$(arg explore)" pkg="tb_stage_sim" type="scripted_driver" name="explorer" output="screen"
        required="$(eval arg('exit_when_done') and arg('save') == '')">
    <param name="tour" value="$(arg tour)"/>
    <param name="steer_on" value="ground_truth"/>
    <param name="max_steps" value="4000"/>
  </node>
  <node if="$(eval arg('save') != '')" pkg="tb_slam" type="map_saver" name="map_saver" output="screen"
        args="-f $(arg save) --after-node /explorer --binary" required="$(arg exit_when_done)"/>
</launch>
