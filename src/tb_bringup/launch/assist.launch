<launch>
  <!-- Simulator + map source + DWA arbiter + DQL agent: the agent's /cmd_vel goes through the arbiter (Fig. 3b). -->
  <arg name="world" default="maze_physical"/>
  <arg name="noise" default="none"/>
  <arg name="seed" default="0"/>
  <arg name="method" default="dynamic"/>
  <arg name="episodes" default="77" doc="the paper's physical run: 77 episodes"/>
  <arg name="out" default="$(env PWD)/runs/assist_$(arg method)_s$(arg seed)"/>
  <arg name="reset" default="drive" doc="between episodes: drive (DWA drive-home action) or service (teleport)"/>
  <arg name="assisted_replay" default="executed" doc="what replay stores when the DWA drove: executed, skip or dqn"/>
  <arg name="home" default="" doc="[x, y] (m, map frame) drive home goes to (empty: [0, 0]); fig6 passes the world's spawn"/>
  <arg name="takeover_distance" default="0.17"/>
  <arg name="takeover_lookahead" default="0.0" doc="s: the takeover also on where the DQN's command leads (0: paper)"/>
  <arg name="resume" default="false" doc="continue from out/checkpoint.pt"/>
  <arg name="evaluate" default="" doc="path of a checkpoint: greedy evaluation (out/eval.csv) instead of training"/>
  <arg name="respawn" default="false"
       doc="restart the simulator, SLAM, the arbiter and the agent if one dies; the agent then resumes its run"/>
  <arg name="required" default="true"/>
  <arg name="overrides" default="{}"/>
  <arg name="record" default="false" doc="record a bag of scan, odom, commands, arbiter state, goal, metrics, map, tf"/>
  <arg name="view" default="false" doc="write a live PNG view to OUT/view/live.png every view_period wall s"/>
  <arg name="view_period" default="2.0"/>
  <arg name="bag" default="$(arg out)/run.bag" doc="where record:=true writes the bag"/>
  <arg name="bag_lz4" default="false" doc="record: LZ4-compressed chunks"/>
  <arg name="bag_split_size" default="0" doc="record: MB per file (BAG_0.bag, ...; read back as BAG); 0: one file"/>
  <arg name="bag_split_duration" default="" doc="record: time per file (e.g. 10m) instead of bag_split_size"/>

  <arg name="map_source" default="world"
       doc="world: the world's ground-truth raster; saved: map:= with localization; slam: live SLAM mapping"/>
  <arg name="map" default="" doc="map_source saved: the map YAML (e.g. from tb_slam mapping.launch save:=)"/>
  <arg name="pose_frame" default="$(eval '' if arg('map_source') == 'world' else 'map')"
       doc="the agent's pose: empty = /odom, map = tf map -> base_footprint (SLAM's estimate)"/>

  <include file="$(find tb_stage_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="noise" value="$(arg noise)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <node if="$(eval arg('map_source') == 'world')" pkg="tb_stage_sim" type="world_map_server" name="world_map_server">
    <param name="world" value="$(arg world)"/>
  </node>
  <include if="$(eval arg('map_source') == 'saved')" file="$(find tb_slam)/launch/localization.launch">
    <arg name="map" value="$(arg map)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <include if="$(eval arg('map_source') == 'slam')" file="$(find tb_slam)/launch/slam.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <include file="$(find tb_dwa_assist)/launch/arbiter.launch">
    <arg name="takeover_distance" value="$(arg takeover_distance)"/>
    <arg name="takeover_lookahead" value="$(arg takeover_lookahead)"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <include file="$(find tb_dql_agent)/launch/agent.launch">
    <arg name="method" value="$(arg method)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="out" value="$(arg out)"/>
    <arg name="reset" value="$(arg reset)"/>
    <arg name="home" value="$(arg home)"/>
    <arg name="evaluate" value="$(arg evaluate)"/>
    <arg name="resume" value="$(eval str(arg('resume')).lower() == 'true' or str(arg('respawn')).lower() == 'true')"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="assisted_replay" value="$(arg assisted_replay)"/>
    <arg name="cmd_vel_topic" value="/dql/cmd_vel"/>
    <arg name="pose_frame" value="$(arg pose_frame)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="overrides" value="$(arg overrides)"/>
  </include>
  <include if="$(arg view)" file="$(find tb_bringup)/launch/live_view.launch">
    <arg name="out" value="$(arg out)/view"/>
    <arg name="period" value="$(arg view_period)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="pose_frame" value="$(arg pose_frame)"/>
  </include>
  <include if="$(arg record)" file="$(find tb_bringup)/launch/record.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="lz4" value="$(arg bag_lz4)"/>
    <arg name="split_size" value="$(arg bag_split_size)"/>
    <arg name="split_duration" value="$(arg bag_split_duration)"/>
  </include>
</launch>
