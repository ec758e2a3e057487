<!-- The simulator pipeline in real time for scripts/soak: camera_node (sim,
     640x480 at the scene's 25 Hz by default, exposure bracketing with limit
     probing), stereo_node and mapper_node as in hdr_stereo_sim.launch (as
     nodelets of one manager, as vehicle.launch runs them; nodelets:=false: as
     three nodes), on a looping scene, with soak_monitor measuring frames, latency, CPU and memory
     until `duration` (wall seconds from the first frame) is over; then the run
     ends. width, height, rate and disparities size the camera and the search
     (a Bumblebee XB3 head: 1280x960 at 15 Hz, 128 disparities).
       roslaunch hdr_stereo soak.launch scene:=<looping scene file> duration:=600 -->
<launch>
  <arg name="scene" doc="scene name or file; scripts/soak writes a looping one" />
  <arg name="duration" default="600" doc="wall time to soak [s], from the first frame" />
  <arg name="output_dir" default="$(env PWD)/results/soak" />
  <arg name="mode" default="bracket" />
  <arg name="rate_factor" default="1.0" />
  <arg name="width" default="640" doc="image width [pixels]; the optics keep their field of view" />
  <arg name="height" default="480" doc="image height [pixels]" />
  <arg name="rate" default="0" doc="frame rate [Hz]; 0: the scene's" />
  <arg name="disparities" default="64" doc="disparities searched, multiple of 16" />
  <arg name="nodelets" default="true"
       doc="camera, stereo and mapper as nodelets in one manager; false: as three nodes" />

  <param name="/use_sim_time" value="true" />

  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="soak_manager" args="manager"
        output="screen" required="true" />
  <!-- The camera's private parameters, the same for the node and the nodelet. -->
  <group ns="camera">
    <param name="backend" value="sim" />
    <param name="scene" value="$(arg scene)" />
    <param name="mode" value="$(arg mode)" />
    <param name="publish_clock" value="true" />
    <param name="rate_factor" value="$(arg rate_factor)" />
    <param name="width" value="$(arg width)" />
    <param name="height" value="$(arg height)" />
    <param name="frame_rate" value="$(arg rate)" />
    <param name="wait_for_stereo" value="20" />
  </group>
  <node unless="$(arg nodelets)" pkg="hdr_stereo" type="camera_node" name="camera"
        output="screen" required="true" />
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="camera"
        args="load hdr_stereo/camera soak_manager" output="screen" required="true" />

  <!-- The simulator's raw images are rectified already. -->
  <param name="stereo/disparity_range" value="$(arg disparities)" />
  <node unless="$(arg nodelets)" pkg="hdr_stereo" type="stereo_node" name="stereo" output="screen">
    <remap from="left/image_rect" to="left/image_raw" />
    <remap from="right/image_rect" to="right/image_raw" />
  </node>
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="stereo"
        args="load hdr_stereo/stereo soak_manager" output="screen" required="true">
    <remap from="left/image_rect" to="left/image_raw" />
    <remap from="right/image_rect" to="right/image_raw" />
  </node>

  <include file="$(find hdr_stereo)/launch/mapper.launch">
    <arg name="camera" value="/" />
    <arg name="manager" value="soak_manager" if="$(arg nodelets)" />
  </include>

  <!-- In the manager the clouds reach it as pointers (a 1280x960 points2 is
       39 MB); it ends the manager, and so the run, when it is done. -->
  <group ns="soak_monitor">
    <param name="duration" value="$(arg duration)" />
    <param name="output_dir" value="$(arg output_dir)" />
  </group>
  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="soak_monitor"
        args="load hdr_stereo/soak_monitor soak_manager" output="screen" required="true">
    <!-- The processes sampled (by name: soak_manager, not the main job's
         pipeline_manager, which may run beside it): the manager holds all three. -->
    <rosparam param="nodes">[soak_manager]</rosparam>
  </node>
  <node unless="$(arg nodelets)" pkg="hdr_stereo" type="soak_monitor" name="soak_monitor"
        output="screen" required="true">
    <rosparam param="nodes">[camera, stereo, mapper]</rosparam>
  </node>
</launch>
