<!-- The main job on the simulated camera. -->
<launch>
  <node pkg="hdr_stereo" type="camera_node" name="camera" output="screen" required="true" />
</launch>
