<launch>
  <!-- Headless demo: a scripted robot tours maze_physical in lockstep; world, trajectory and last scan go to a PNG. -->
  <arg name="world" default="maze_physical"/>
  <arg name="noise" default="stress"/>
  <arg name="seed" default="0"/>
  <arg name="out" default="$(env PWD)/out/demo_maze.png" doc="PNG written when the tour ends"/>
  <include file="$(find tb_stage_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="mode" value="lockstep"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <node pkg="tb_stage_sim" type="scripted_driver" name="scripted_driver" output="screen" required="true">
    <param name="out" value="$(arg out)"/>
  </node>
</launch>
