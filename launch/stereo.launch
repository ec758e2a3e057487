<launch>
  <!-- stereo_node on a stereo camera namespace, as stereo_image_proc would run:
         roslaunch hdr_stereo stereo.launch camera:=stereo rectify:=true
       or as the hdr_stereo/stereo nodelet in a manager (e.g. next to
       stereo_image_proc's), as stereo_image_proc.launch's manager:= does:
         roslaunch hdr_stereo stereo.launch manager:=/stereo_manager
       Matcher parameters: cfg/Stereo.cfg (also live with rqt_reconfigure). -->
  <arg name="camera" default="stereo" />
  <arg name="rectify" default="false" doc="match left/image_raw after rectifying it from camera_info" />
  <arg name="approximate_sync" default="false" />
  <arg name="window" default="15" doc="correlation_window_size, odd 5..21" />
  <arg name="disparities" default="64" doc="disparity_range, multiple of 16" />
  <arg name="manager" default=""
       doc="nodelet manager to load hdr_stereo/stereo into (a name resolved in the camera namespace); empty: run stereo_node" />
  <group ns="$(arg camera)">
    <group ns="stereo_node">
      <param name="rectify" value="$(arg rectify)" />
      <param name="approximate_sync" value="$(arg approximate_sync)" />
      <param name="correlation_window_size" value="$(arg window)" />
      <param name="disparity_range" value="$(arg disparities)" />
    </group>
    <node if="$(eval arg('manager') == '')" pkg="hdr_stereo" type="stereo_node" name="stereo_node"
          output="screen" />
    <node unless="$(eval arg('manager') == '')" pkg="nodelet" type="nodelet" name="stereo_node"
          args="load hdr_stereo/stereo $(arg manager)" output="screen" />
  </group>
</launch>
