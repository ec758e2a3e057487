<!-- mapper_node alone: fuses points2 (e.g. from stereo_node) into a log-odds
     OctoMap in world_frame. Parameters and their ranges: README, cfg/Mapper.cfg. -->
<launch>
  <arg name="points" default="points2" />
  <arg name="world_frame" default="world" />
  <arg name="resolution" default="0.25" />
  <arg name="hit_threshold" default="2" />
  <arg name="max_range" default="15.0" />
  <arg name="map_file" default="" />
  <node pkg="hdr_stereo" type="mapper_node" name="mapper" output="screen">
    <remap from="points2" to="$(arg points)" />
    <param name="world_frame" value="$(arg world_frame)" />
    <param name="resolution" value="$(arg resolution)" />
    <param name="hit_threshold" value="$(arg hit_threshold)" />
    <param name="max_range" value="$(arg max_range)" />
    <param name="map_file" value="$(arg map_file)" />
  </node>
</launch>
