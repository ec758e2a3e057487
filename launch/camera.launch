<!-- camera_node alone: exposure bracketing with limit probing on the simulator
     (default) or on an IIDC pair through libdc1394, in the namespace `camera`
     (stereo), where stereo.launch and mapper.launch look by default.
       roslaunch hdr_stereo camera.launch                          simulator, wall time
       roslaunch hdr_stereo camera.launch sim_time:=true           simulator drives /clock
       roslaunch hdr_stereo camera.launch backend:=dc1394 left_guid:=0x... right_guid:=0x... \
           video_mode:=640x480_mono8 frame_rate:=25 iso_speed:=400
       roslaunch hdr_stereo camera.launch manager:=/stereo_manager   as the hdr_stereo/camera nodelet
     The dc1394 arguments are camera1394's names; an argument left empty is not
     set, so the node's default holds (doc/dc1394.md lists them with ranges).
     Runtime parameters (mode, pattern, nE, probe): cfg/Camera.cfg, live with
     `rosrun dynamic_reconfigure dynparam set /stereo/camera_node mode fixed`. -->
<launch>
  <arg name="camera" default="stereo" doc="namespace of the topics (left/, right/, exposure_info, ...)" />
  <arg name="backend" default="sim" doc="sim or dc1394" />
  <arg name="mode" default="bracket" doc="bracket, auto, fixed or sweep" />
  <arg name="fixed_setting" default="" doc="mode fixed: the exposure setting 0..100" />
  <arg name="frame_id" default="stereo_optical" doc="frame of the images and camera_info" />
  <arg name="manager" default=""
       doc="nodelet manager to load hdr_stereo/camera into (resolved in the camera namespace); empty: run camera_node" />
  <arg name="base_frame" default="base_link" doc="the vehicle frame the camera is mounted on" />
  <arg name="mount" default="0 0 1.2 -1.5707963 0 -1.5707963"
       doc="base_frame -> frame_id: x y z yaw pitch roll [m, rad], static_transform_publisher's order" />
  <arg name="publish_mount" default="$(eval backend == 'sim')"
       doc="publish the mount on /tf_static; false when the robot's URDF has the camera" />
  <arg name="publish_rect" default="$(eval backend == 'sim')"
       doc="also publish left|right/image_rect: the simulator's images are rectified already; false when image_proc rectifies" />

  <!-- sim backend -->
  <arg name="scene" default="corner_lamp" doc="sim: shipped scene name or a scene file" />
  <arg name="sim_time" default="false" doc="sim: publish /clock (scene time) and use it" />
  <arg name="rate_factor" default="1.0" doc="sim: x real time; 0 as fast as possible" />
  <arg name="world_frame" default="world" doc="sim: the frame its pose world_frame -> base_frame is published in" />

  <!-- dc1394 backend, camera1394's names -->
  <arg name="left_guid" default="" doc="dc1394: left camera GUID" />
  <arg name="right_guid" default="" doc="dc1394: right camera GUID" />
  <arg name="guid" default="" doc="dc1394: one interleaved stereo device (with interleaved:=true)" />
  <arg name="interleaved" default="" doc="dc1394: one device delivering both eyes" />
  <arg name="left_camera_info_url" default="" doc="dc1394: calibration of the left camera" />
  <arg name="right_camera_info_url" default="" doc="dc1394: calibration of the right camera" />
  <arg name="video_mode" default="" doc="dc1394: e.g. 640x480_mono8, format7_mode0" />
  <arg name="frame_rate" default="" doc="dc1394: Hz" />
  <arg name="iso_speed" default="" doc="dc1394: 100, 200, 400 or 800 Mb/s" />
  <arg name="bayer_pattern" default="" doc="dc1394: auto, none, rggb, gbrg, grbg, bggr" />
  <arg name="format7_color_coding" default="" doc="dc1394: mono8, mono16, raw8, raw16" />
  <arg name="format7_x_offset" default="" doc="dc1394: Format7 ROI [pixels]" />
  <arg name="format7_y_offset" default="" doc="dc1394: Format7 ROI [pixels]" />
  <arg name="format7_roi_width" default="" doc="dc1394: Format7 ROI [pixels]; 0: the full sensor" />
  <arg name="format7_roi_height" default="" doc="dc1394: Format7 ROI [pixels]; 0: the full sensor" />
  <arg name="external_trigger" default="" doc="dc1394: hardware trigger" />
  <arg name="trigger_source" default="" doc="dc1394: trigger input 0..3" />
  <arg name="trigger_rising_edge" default="" doc="dc1394: trigger polarity" />
  <arg name="format7_packet_size" default="" doc="dc1394: Format7 bytes per packet; 0: computed from frame_rate and the bus bandwidth" />
  <arg name="embedded_frame_info" default="" doc="dc1394: Point Grey embedded frame info (exposure and frame counter in each frame)" />
  <arg name="dma_buffers" default="" doc="dc1394: capture ring [frames]" />
  <arg name="load_factory_defaults" default="" doc="dc1394: reset the cameras' features at open" />
  <arg name="shutter_delay_frames" default="" doc="dc1394: frames from a shutter command to its effect" />
  <arg name="gain_delay_frames" default="" doc="dc1394: frames from a gain command to its effect" />

  <param name="/use_sim_time" value="true" if="$(arg sim_time)" />
  <group ns="$(arg camera)">
    <!-- The private parameters, the same for the node and the nodelet. -->
    <group ns="camera_node">
      <param name="backend" value="$(arg backend)" />
      <param name="mode" value="$(arg mode)" />
      <param name="fixed_setting" value="$(arg fixed_setting)" if="$(eval fixed_setting != '')" />
      <param name="frame_id" value="$(arg frame_id)" />
      <param name="publish_rect" value="$(arg publish_rect)" />
      <param name="base_frame" value="$(arg base_frame)" />
      <param name="mount" type="str" value="$(arg mount)" />
      <param name="publish_mount" value="$(arg publish_mount)" />
      <group if="$(eval backend == 'sim')">
        <param name="scene" value="$(arg scene)" />
        <param name="publish_clock" value="$(arg sim_time)" />
        <param name="rate_factor" value="$(arg rate_factor)" />
        <param name="world_frame" value="$(arg world_frame)" />
      </group>
      <group unless="$(eval backend == 'sim')">
        <param name="left_camera_info_url" value="$(arg left_camera_info_url)" />
        <param name="right_camera_info_url" value="$(arg right_camera_info_url)" />
        <param name="left_guid" type="str" value="$(arg left_guid)" if="$(eval left_guid != '')" />
        <param name="right_guid" type="str" value="$(arg right_guid)" if="$(eval right_guid != '')" />
        <param name="guid" type="str" value="$(arg guid)" if="$(eval guid != '')" />
        <param name="interleaved" value="$(arg interleaved)" if="$(eval interleaved != '')" />
        <param name="video_mode" type="str" value="$(arg video_mode)" if="$(eval video_mode != '')" />
        <param name="frame_rate" type="double" value="$(arg frame_rate)" if="$(eval frame_rate != '')" />
        <param name="iso_speed" type="int" value="$(arg iso_speed)" if="$(eval iso_speed != '')" />
        <param name="bayer_pattern" type="str" value="$(arg bayer_pattern)" if="$(eval bayer_pattern != '')" />
        <param name="format7_color_coding" type="str" value="$(arg format7_color_coding)"
               if="$(eval format7_color_coding != '')" />
        <param name="format7_x_offset" type="int" value="$(arg format7_x_offset)" if="$(eval format7_x_offset != '')" />
        <param name="format7_y_offset" type="int" value="$(arg format7_y_offset)" if="$(eval format7_y_offset != '')" />
        <param name="format7_roi_width" type="int" value="$(arg format7_roi_width)"
               if="$(eval format7_roi_width != '')" />
        <param name="format7_roi_height" type="int" value="$(arg format7_roi_height)"
               if="$(eval format7_roi_height != '')" />
        <param name="external_trigger" value="$(arg external_trigger)" if="$(eval external_trigger != '')" />
        <param name="trigger_source" type="int" value="$(arg trigger_source)" if="$(eval trigger_source != '')" />
        <param name="trigger_rising_edge" value="$(arg trigger_rising_edge)"
               if="$(eval trigger_rising_edge != '')" />
        <param name="format7_packet_size" type="int" value="$(arg format7_packet_size)"
               if="$(eval format7_packet_size != '')" />
        <param name="embedded_frame_info" value="$(arg embedded_frame_info)"
               if="$(eval embedded_frame_info != '')" />
        <param name="dma_buffers" type="int" value="$(arg dma_buffers)" if="$(eval dma_buffers != '')" />
        <param name="load_factory_defaults" value="$(arg load_factory_defaults)"
               if="$(eval load_factory_defaults != '')" />
        <param name="shutter_delay_frames" type="int" value="$(arg shutter_delay_frames)"
               if="$(eval shutter_delay_frames != '')" />
        <param name="gain_delay_frames" type="int" value="$(arg gain_delay_frames)"
               if="$(eval gain_delay_frames != '')" />
      </group>
    </group>
    <node if="$(eval arg('manager') == '')" pkg="hdr_stereo" type="camera_node" name="camera_node"
          output="screen" required="true" />
    <node unless="$(eval arg('manager') == '')" pkg="nodelet" type="nodelet" name="camera_node"
          args="load hdr_stereo/camera $(arg manager)" output="screen" required="true" />
  </group>
</launch>
