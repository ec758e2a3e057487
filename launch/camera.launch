<!-- camera_node alone: exposure bracketing with limit probing on the simulator
     (default) or on an IIDC pair through libdc1394.
       roslaunch hdr_stereo camera.launch                          simulator, wall time
       roslaunch hdr_stereo camera.launch sim_time:=true           simulator drives /clock
       roslaunch hdr_stereo camera.launch backend:=dc1394 left_guid:=0x... right_guid:=0x...
       roslaunch hdr_stereo camera.launch manager:=/stereo_manager   as the hdr_stereo/camera nodelet
     Runtime parameters (mode, pattern, nE, probe): cfg/Camera.cfg, live with rqt_reconfigure. -->
<launch>
  <arg name="camera" default="stereo" doc="namespace of the topics (left/, right/, exposure_info, ...)" />
  <arg name="backend" default="sim" doc="sim or dc1394" />
  <arg name="mode" default="bracket" doc="bracket, auto, fixed or sweep" />
  <arg name="scene" default="corner_lamp" doc="sim: shipped scene name or a scene file" />
  <arg name="sim_time" default="false" doc="sim: publish /clock (scene time) and use it" />
  <arg name="rate_factor" default="1.0" doc="sim: x real time; 0 as fast as possible" />
  <arg name="left_guid" default="" doc="dc1394: left camera GUID" />
  <arg name="right_guid" default="" doc="dc1394: right camera GUID" />
  <arg name="left_camera_info_url" default="" doc="dc1394: calibration of the left camera" />
  <arg name="right_camera_info_url" default="" doc="dc1394: calibration of the right camera" />
  <arg name="manager" default=""
       doc="nodelet manager to load hdr_stereo/camera into (resolved in the camera namespace); empty: run camera_node" />

  <param name="/use_sim_time" value="true" if="$(arg sim_time)" />
  <group ns="$(arg camera)">
    <!-- The private parameters, the same for the node and the nodelet. -->
    <group ns="camera_node">
      <param name="backend" value="$(arg backend)" />
      <param name="mode" value="$(arg mode)" />
      <param name="scene" value="$(arg scene)" />
      <param name="publish_clock" value="$(arg sim_time)" />
      <param name="rate_factor" value="$(arg rate_factor)" />
      <param name="left_guid" value="$(arg left_guid)" />
      <param name="right_guid" value="$(arg right_guid)" />
      <param name="left_camera_info_url" value="$(arg left_camera_info_url)" />
      <param name="right_camera_info_url" value="$(arg right_camera_info_url)" />
    </group>
    <node if="$(eval arg('manager') == '')" pkg="hdr_stereo" type="camera_node" name="camera_node"
          output="screen" required="true" />
    <node unless="$(eval arg('manager') == '')" pkg="nodelet" type="nodelet" name="camera_node"
          args="load hdr_stereo/camera $(arg manager)" output="screen" required="true" />
  </group>
</launch>
