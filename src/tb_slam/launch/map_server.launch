<launch>
  <!-- Serve a saved map (map_server's YAML + PGM) on /map. -->
  <arg name="map" doc="path to the map YAML"/>
  <arg name="frame_id" default="map"/>
  <node pkg="tb_slam" type="map_server" name="map_server" args="$(arg map)" output="screen" required="true">
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>
