<!-- The main job on the simulated camera: camera_node (sim backend, exposure
     bracketing with limit probing), stereo_node and mapper_node on simulated
     time, until the scene's drive is over; then sim_run_monitor saves the map,
     draws it from above and compares it with the ground truth. By default the
     three run as nodelets in one manager (pipeline_manager), so images and
     clouds pass between them as pointers; nodelets:=false runs three nodes.
       roslaunch hdr_stereo hdr_stereo_sim.launch scene:=shed_drive mode:=bracket
     Results: $(arg output_dir)/summary.md, run.yaml, map.bt, map_top.png (and
     run.bag with record:=true); progress.txt while it runs. -->
<launch>
  <arg name="scene" default="shed_drive" doc="shipped scene name or a scene file path" />
  <arg name="mode" default="bracket" doc="bracket, auto, fixed or sweep" />
  <arg name="limits" default="adaptive" doc="bracket settings: adaptive, paper or full (cfg/Camera.cfg)" />
  <arg name="camera" default="realistic" doc="simulated camera preset: realistic or ideal" />
  <arg name="output_dir" default="$(env PWD)/results/$(arg scene)_$(arg mode)" />
  <arg name="rate_factor" default="1.0" doc="scene time per wall time; 0: as fast as the pipeline" />
  <arg name="duration" default="0" doc="scene time to run [s]; 0: the scene's trajectory" />
  <arg name="resolution" default="0.25" doc="map voxel size [m]" />
  <arg name="hit_threshold" default="2" />
  <arg name="sensor_model" default="depth"
       doc="the mapper's: depth (each point's range sigma) or constant (octomap_server's)" />
  <arg name="record" default="false" doc="record the run's topics to output_dir/run.bag" />
  <arg name="rviz" default="false" />
  <arg name="exit_at_end" default="true"
       doc="stop the whole launch when the run is over (scripts/run_demo stops it itself)" />

  <arg name="nodelets" default="true"
       doc="camera, stereo and mapper as nodelets in one manager; false: as three nodes" />

  <param name="/use_sim_time" value="true" />

  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="pipeline_manager" args="manager"
        output="screen" required="true" />

  <!-- The camera's private parameters, the same for the node and the nodelet. -->
  <group ns="camera">
    <param name="backend" value="sim" />
    <param name="scene" value="$(arg scene)" />
    <param name="mode" value="$(arg mode)" />
    <param name="limits" value="$(arg limits)" />
    <param name="camera" value="$(arg camera)" />
    <param name="publish_clock" value="true" />
    <param name="rate_factor" value="$(arg rate_factor)" />
    <!-- Start the scene once stereo_node listens, so the first probe gets its N. -->
    <param name="wait_for_stereo" value="20" />
  </group>
  <node unless="$(arg nodelets)" pkg="hdr_stereo" type="camera_node" name="camera"
        output="screen" required="true" />
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="camera"
        args="load hdr_stereo/camera pipeline_manager" output="screen" required="true" />

  <!-- Named stereo_node, not stereo: /stereo is the camera namespace of
       camera.launch and stereo.launch, where its private parameters would land.
       The simulator's raw images are rectified already (its camera_info has
       R = I, D = 0), so the matcher takes image_raw as its image_rect. -->
  <node unless="$(arg nodelets)" pkg="hdr_stereo" type="stereo_node" name="stereo_node"
        output="screen">
    <remap from="left/image_rect" to="left/image_raw" />
    <remap from="right/image_rect" to="right/image_raw" />
  </node>
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="stereo_node"
        args="load hdr_stereo/stereo pipeline_manager" output="screen" required="true">
    <remap from="left/image_rect" to="left/image_raw" />
    <remap from="right/image_rect" to="right/image_raw" />
  </node>

  <include file="$(find hdr_stereo)/launch/mapper.launch">
    <arg name="camera" value="/" />
    <arg name="resolution" value="$(arg resolution)" />
    <arg name="hit_threshold" value="$(arg hit_threshold)" />
    <arg name="save_directory" value="$(arg output_dir)" />
    <arg name="sensor_model" value="$(arg sensor_model)" />
    <arg name="manager" value="pipeline_manager" if="$(arg nodelets)" />
  </include>

  <!-- Not required: at the end it stops roslaunch as Ctrl-C does (a required
       node ending is reported as a failure). -->
  <node pkg="hdr_stereo" type="sim_run_monitor" name="run_monitor" output="screen">
    <param name="end_launch" value="$(arg exit_at_end)" />
    <param name="scene" value="$(arg scene)" />
    <param name="mode" value="$(arg mode)" />
    <param name="limits" value="$(arg limits)" />
    <param name="output_dir" value="$(arg output_dir)" />
    <param name="resolution" value="$(arg resolution)" />
    <param name="duration" value="$(arg duration)" if="$(eval arg('duration') > 0)" />
  </node>

  <!-- In output_dir, which run_monitor may not have made yet. -->
  <node if="$(arg record)" pkg="hdr_stereo" type="make_dir_then.py" name="record"
        args="$(arg output_dir) rosrun rosbag record -O $(arg output_dir)/run.bag /clock /tf /tf_static /left/image_raw /right/image_raw
              /left/camera_info /right/camera_info /exposure_info /exposure_limits
              /disparity_stats /map_stats" />

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find hdr_stereo)/config/hdr_stereo.rviz" />
</launch>
