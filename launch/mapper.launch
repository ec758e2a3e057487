<!-- mapper_node alone: fuses points2 (e.g. from stereo_node) into a log-odds
     OctoMap in world_frame, in the namespace `camera` (stereo), beside
     camera.launch and stereo.launch. Parameters and their ranges: README,
     cfg/Mapper.cfg.
       roslaunch hdr_stereo mapper.launch                          /stereo/mapper on /stereo/points2
       roslaunch hdr_stereo mapper.launch manager:=/pipeline_manager   hdr_stereo/mapper nodelet
       roslaunch hdr_stereo mapper.launch camera:=/ points:=/cloud  at the root, on another cloud -->
<launch>
  <arg name="camera" default="stereo" doc="namespace of the mapper, its topics and services" />
  <arg name="points" default="points2" doc="the cloud to fuse (resolved in the namespace)" />
  <arg name="world_frame" default="world" />
  <arg name="resolution" default="0.25" />
  <arg name="hit_threshold" default="2" />
  <arg name="max_range" default="0.0"
       doc="[m]; 0: the sensor model's own (depth: where a point's range sigma reaches half a voxel; constant: 15 m)" />
  <arg name="sensor_model" default="depth"
       doc="depth (from each point's range sigma, stereo_node's clouds) or constant (octomap_server's)" />
  <arg name="map_file" default="" />
  <arg name="save_directory" default=""
       doc="save_map and autosave write only here or below; empty: the node's default, $ROS_HOME (~/.ros)" />
  <arg name="manager" default=""
       doc="nodelet manager to load hdr_stereo/mapper into; empty: run mapper_node" />
  <arg name="name" default="mapper" doc="node (or nodelet) name; its private parameters" />

  <group ns="$(arg camera)">
    <!-- The private parameters, the same for the node and the nodelet. -->
    <group ns="$(arg name)">
      <param name="world_frame" value="$(arg world_frame)" />
      <param name="resolution" value="$(arg resolution)" />
      <param name="hit_threshold" value="$(arg hit_threshold)" />
      <param name="max_range" value="$(arg max_range)" />
      <param name="sensor_model" value="$(arg sensor_model)" />
      <param name="map_file" value="$(arg map_file)" />
      <param if="$(eval arg('save_directory') != '')" name="save_directory"
             value="$(arg save_directory)" />
    </group>
    <node if="$(eval arg('manager') == '')" pkg="hdr_stereo" type="mapper_node" name="$(arg name)"
          output="screen">
      <remap from="points2" to="$(arg points)" />
    </node>
    <node unless="$(eval arg('manager') == '')" pkg="nodelet" type="nodelet" name="$(arg name)"
          args="load hdr_stereo/mapper $(arg manager)" output="screen">
      <remap from="points2" to="$(arg points)" />
    </node>
  </group>
</launch>
