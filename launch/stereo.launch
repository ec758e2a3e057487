<launch>
  <!-- stereo_node on a stereo camera namespace, as stereo_image_proc would run:
         roslaunch hdr_stereo stereo.launch camera:=stereo rectify:=true
       Matcher parameters: cfg/Stereo.cfg (also live with rqt_reconfigure). -->
  <arg name="camera" default="stereo" />
  <arg name="rectify" default="false" doc="match left/image_raw after rectifying it from camera_info" />
  <arg name="approximate_sync" default="false" />
  <arg name="window" default="15" doc="correlation_window_size, odd 5..21" />
  <arg name="disparities" default="64" doc="disparity_range, multiple of 16" />
  <group ns="$(arg camera)">
    <node pkg="hdr_stereo" type="stereo_node" name="stereo_node" output="screen">
      <param name="rectify" value="$(arg rectify)" />
      <param name="approximate_sync" value="$(arg approximate_sync)" />
      <param name="correlation_window_size" value="$(arg window)" />
      <param name="disparity_range" value="$(arg disparities)" />
    </node>
  </group>
</launch>
