<!-- The simulator pipeline in real time for scripts/soak: camera_node (sim,
     640x480 at the scene's 25 Hz by default, exposure bracketing with limit
     probing), stereo_node and mapper_node as in hdr_stereo_sim.launch, on a
     looping scene, with soak_monitor measuring frames, latency, CPU and memory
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

  <param name="/use_sim_time" value="true" />

  <node pkg="hdr_stereo" type="camera_node" name="camera" output="screen" required="true">
    <param name="backend" value="sim" />
    <param name="scene" value="$(arg scene)" />
    <param name="mode" value="$(arg mode)" />
    <param name="publish_clock" value="true" />
    <param name="rate_factor" value="$(arg rate_factor)" />
    <param name="width" value="$(arg width)" />
    <param name="height" value="$(arg height)" />
    <param name="frame_rate" value="$(arg rate)" />
    <param name="wait_for_stereo" value="20" />
  </node>

  <!-- The simulator's raw images are rectified already. -->
  <node pkg="hdr_stereo" type="stereo_node" name="stereo" output="screen">
    <remap from="left/image_rect" to="left/image_raw" />
    <remap from="right/image_rect" to="right/image_raw" />
    <param name="disparity_range" value="$(arg disparities)" />
  </node>

  <include file="$(find hdr_stereo)/launch/mapper.launch">
    <arg name="camera" value="/" />
  </include>

  <node pkg="hdr_stereo" type="soak_monitor" name="soak_monitor" output="screen" required="true">
    <param name="duration" value="$(arg duration)" />
    <param name="output_dir" value="$(arg output_dir)" />
    <rosparam param="nodes">[camera, stereo, mapper]</rosparam>
  </node>
</launch>
