<!-- The pipeline on a vehicle: camera (IIDC pair through libdc1394 by
     default), stereo and mapper as nodelets of one manager in one namespace
     (`camera`, default stereo), the camera mount base_link -> stereo_optical
     on /tf_static (from `mount`), and the map in the robot's odometry frame (odom),
     whose odom -> base_link the robot's own localisation publishes.
       roslaunch hdr_stereo vehicle.launch left_guid:=0x... right_guid:=0x... \
           left_camera_info_url:=file://$HOME/.ros/camera_info/left.yaml \
           right_camera_info_url:=file://$HOME/.ros/camera_info/right.yaml \
           mount:="0.3 0 1.1 -1.5707963 0 -1.5707963"
       roslaunch hdr_stereo vehicle.launch backend:=sim sim_time:=true
           the same file on the simulator, which then publishes odom -> base_link
     Two machines (doc/vehicle.md): mapper:=false here, and on the base station
       roslaunch hdr_stereo mapper.launch world_frame:=odom
     Topics: /stereo/left|right/image_raw, camera_info, disparity, points2,
     occupied_cells_vis_array, map_stats; services /stereo/save_map, reset,
     clear_bbx. Every camera.launch argument (camera1394's names) passes
     through; doc/vehicle.md lists them. -->
<launch>
  <arg name="camera" default="stereo" doc="namespace of every topic, node and service" />
  <arg name="backend" default="dc1394" doc="dc1394 (the cameras) or sim (the simulator, for testing)" />
  <arg name="world_frame" default="odom" doc="the frame the map is in: the robot's odometry frame" />
  <arg name="base_frame" default="base_link" doc="the robot's body frame, where the camera is mounted" />
  <arg name="frame_id" default="stereo_optical" doc="the left camera's optical frame" />
  <arg name="mount" default="0 0 1.2 -1.5707963 0 -1.5707963"
       doc="base_frame -> frame_id: x y z yaw pitch roll [m, rad] (static_transform_publisher's order)" />
  <arg name="publish_mount" default="true"
       doc="publish the mount on /tf_static; false when the robot's URDF (robot_state_publisher) has the camera" />
  <arg name="camera_and_stereo" default="true" doc="run camera and stereo (false: the mapper alone)" />
  <arg name="mapper" default="true" doc="run the mapper (false: it runs on a base station)" />
  <arg name="rectify" default="$(eval backend != 'sim')"
       doc="stereo rectifies the raw images from camera_info (the simulator's are rectified already)" />
  <arg name="manager" default="nodelet_manager"
       doc="the nodelet manager of camera, stereo (and mapper), in the namespace" />

  <!-- camera.launch's own arguments, passed through -->
  <arg name="mode" default="bracket" />
  <arg name="fixed_setting" default="" />
  <arg name="publish_rect" default="$(eval backend == 'sim')" />
  <arg name="scene" default="shed_drive" doc="sim: the scene" />
  <arg name="sim_time" default="false" />
  <arg name="rate_factor" default="1.0" />
  <arg name="left_guid" default="" />
  <arg name="right_guid" default="" />
  <arg name="guid" default="" />
  <arg name="interleaved" default="" />
  <arg name="left_camera_info_url" default="" />
  <arg name="right_camera_info_url" default="" />
  <arg name="video_mode" default="" />
  <arg name="frame_rate" default="" />
  <arg name="iso_speed" default="" />
  <arg name="bayer_pattern" default="" />
  <arg name="format7_color_coding" default="" />
  <arg name="format7_x_offset" default="" />
  <arg name="format7_y_offset" default="" />
  <arg name="format7_roi_width" default="" />
  <arg name="format7_roi_height" default="" />
  <arg name="external_trigger" default="" />
  <arg name="trigger_source" default="" />
  <arg name="trigger_rising_edge" default="" />
  <arg name="format7_packet_size" default="" />
  <arg name="embedded_frame_info" default="" />
  <arg name="dma_buffers" default="" />
  <arg name="load_factory_defaults" default="" />
  <arg name="shutter_delay_frames" default="" />
  <arg name="gain_delay_frames" default="" />

  <!-- stereo.launch's and mapper.launch's -->
  <arg name="approximate_sync" default="false" />
  <arg name="window" default="15" />
  <arg name="disparities" default="64" />
  <arg name="resolution" default="0.25" />
  <arg name="hit_threshold" default="2" />
  <arg name="max_range" default="0.0" doc="0: the sensor model's own range" />
  <arg name="map_file" default="" />
  <arg name="save_directory" default="" doc="save_map writes only here or below; empty: $ROS_HOME" />

  <node if="$(arg camera_and_stereo)" ns="$(arg camera)" pkg="nodelet" type="nodelet"
        name="$(arg manager)" args="manager" output="screen" required="true" />


  <group if="$(arg camera_and_stereo)">
    <!-- The camera node publishes the mount (and, on the simulator, odom -> base_link). -->
    <include file="$(find hdr_stereo)/launch/camera.launch" pass_all_args="true" />
    <include file="$(find hdr_stereo)/launch/stereo.launch">
      <arg name="camera" value="$(arg camera)" />
      <arg name="manager" value="$(arg manager)" />
      <arg name="rectify" value="$(arg rectify)" />
      <arg name="approximate_sync" value="$(arg approximate_sync)" />
      <arg name="window" value="$(arg window)" />
      <arg name="disparities" value="$(arg disparities)" />
    </include>
  </group>

  <include if="$(arg mapper)" file="$(find hdr_stereo)/launch/mapper.launch">
    <arg name="camera" value="$(arg camera)" />
    <!-- Alone (a base station), the mapper is a node of its own. -->
    <arg name="manager" value="$(eval manager if camera_and_stereo else '')" />
    <arg name="world_frame" value="$(arg world_frame)" />
    <arg name="resolution" value="$(arg resolution)" />
    <arg name="hit_threshold" value="$(arg hit_threshold)" />
    <arg name="max_range" value="$(arg max_range)" />
    <arg name="map_file" value="$(arg map_file)" />
    <arg name="save_directory" value="$(arg save_directory)" />
  </include>
</launch>
