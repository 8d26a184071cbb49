<launch>
  <!-- The 2D simulator standing in for a TurtleBot3 Burger's bringup: /scan, /odom, /cmd_vel, tf, /clock. -->
  <arg name="world" default="maze_physical" doc="shipped world name (arena_4x4, maze_physical) or path to a world YAML"/>
  <arg name="mode" default="lockstep" doc="lockstep: one control period per /cmd_vel; realtime: wall clock x real_time_factor"/>
  <arg name="seed" default="0" doc="seed of the simulator's single RNG (noise)"/>
  <arg name="noise" default="none" doc="sensor/odometry noise profile: none, gazebo, lds01 or stress (config/noise_*.yaml; realistic is stress)"/>
  <arg name="lidar_model" default="lds01" doc="lds01: 360 beams; lds02: 230-260 beams, a different count every scan (config/lidar_*.yaml)"/>
  <arg name="no_return" default="" doc="override the no-return value of /scan: inf or zero (empty: from the profile)"/>
  <arg name="real_time_factor" default="1.0" doc="realtime mode: sim seconds per wall second"/>
  <arg name="clock_rate" default="100.0" doc="realtime mode: /clock ticks per sim second"/>
  <arg name="control_period" default="0.2" doc="s of sim time per step (the LDS-01 scan period)"/>
  <arg name="cmd_vel_timeout" default="0.5" doc="realtime mode: stop when no /cmd_vel for this long (sim s)"/>
  <arg name="services" default="true" doc="false: only a robot's bringup interface (no reset/teleport/set_goal, no contacts)"/>
  <arg name="stamp_offset" default="0.0" doc="s added to the sensor stamps, not to /clock: a robot clock ahead of the PC's"/>
  <arg name="static_tf" default="true"
       doc="publish base_footprint -> base_link -> base_scan; false: as turtlebot3_robot.launch, which leaves them to robot_state_publisher"/>
  <arg name="wheel_limits" default="false"
       doc="true: each wheel at most 0.2097 m/s, clamped on its own as the Burger's OpenCR firmware does; false: none, as Gazebo"/>
  <arg name="battery" default="[]"
       doc="battery_state volts over sim time, [[t, V], ...] (linear between, the last held); []: no battery_state"/>
  <arg name="config" default="$(find tb_stage_sim)/config/sim.yaml" doc="simulator physics and sensor model"/>

  <param name="/use_sim_time" value="true"/>
  <arg name="respawn" default="false" doc="restart the simulator if it dies (a fresh world: time and pose start over)"/>
  <node pkg="tb_stage_sim" type="stage_sim_node" name="stage_sim" output="screen" respawn="$(arg respawn)"
        respawn_delay="1">
    <rosparam command="load" file="$(arg config)" ns="sim"/>
    <rosparam command="load" file="$(find tb_stage_sim)/config/noise_$(arg noise).yaml" ns="sim"/>
    <rosparam command="load" file="$(find tb_stage_sim)/config/lidar_$(arg lidar_model).yaml" ns="sim/lidar"/>
    <param name="sim/control_period" value="$(arg control_period)"/>
    <param if="$(arg wheel_limits)" name="sim/max_wheel_speed" value="0.2097"/>
    <param name="sim/lidar/scan_time" value="$(arg control_period)"/>
    <param if="$(eval arg('no_return') != '')" name="sim/lidar/no_return" value="$(arg no_return)"/>
    <param name="world" value="$(arg world)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="clock_rate" value="$(arg clock_rate)"/>
    <param name="cmd_vel_timeout" value="$(arg cmd_vel_timeout)"/>
    <param name="services" value="$(arg services)"/>
    <param name="static_tf" value="$(arg static_tf)"/>
    <param name="stamp_offset" value="$(arg stamp_offset)"/>
    <rosparam param="battery" subst_value="true">$(arg battery)</rosparam>
  </node>
</launch>
