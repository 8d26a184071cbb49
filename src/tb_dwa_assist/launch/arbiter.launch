<launch>
  <!-- The DWA arbiter alone: DQN commands on /dql/cmd_vel in, /cmd_vel out. -->
  <arg name="config" default="$(find tb_dwa_assist)/config/dwa.yaml"/>
  <arg name="takeover_distance" default="0.17" doc="m: DWA drives when the closest obstacle is this close"/>
  <arg name="takeover_lookahead" default="0.0"
       doc="s: also when the DQN's command would bring it this close this soon (0: the paper's rule; 0.2 for a noisy LiDAR)"/>
  <arg name="sync_to_clock" default="true" doc="true with the lockstep simulator, false on a robot"/>
  <arg name="respawn" default="false" doc="restart the arbiter if it dies"/>
  <node pkg="tb_dwa_assist" type="dwa_arbiter" name="dwa_arbiter" output="screen" respawn="$(arg respawn)"
        respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
    <param name="takeover_distance" value="$(arg takeover_distance)"/>
    <param name="takeover_lookahead" value="$(arg takeover_lookahead)"/>
    <param name="sync_to_clock" value="$(arg sync_to_clock)"/>
  </node>
</launch>
