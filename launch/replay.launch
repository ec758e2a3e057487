<!-- A recorded run through stereo and mapper again: rosbag play publishing the clock
     (the bag's time) into the stereo matcher and the mapper on use_sim_time,
     as nodelets in one manager (nodelets:=false: two nodes).
       roslaunch hdr_stereo replay.launch bag:=$PWD/results/shed_drive_bracket/run.bag rate:=0.5
     The bag needs /tf, left|right/<image>, left|right/camera_info (and
     exposure_info for the cycle merge) under the namespace `camera`. Playback
     starts once the nodes subscribe. Afterwards the mapper still runs:
       rosservice call /save_map "path: '$HOME/.ros/replayed.bt'"
     (save_map writes only under save_directory, default $ROS_HOME: ~/.ros) -->
<launch>
  <arg name="bag" doc="the bag file (absolute path)" />
  <arg name="rate" default="1.0" doc="playback rate, x the recording's speed" />
  <arg name="camera" default="/" doc="namespace of the camera topics in the bag, e.g. /stereo" />
  <arg name="image" default="image_raw"
       doc="the rectified images' topic name: image_raw for the simulator's (rectified already), image_rect for stereo_image_proc's" />
  <arg name="rectify" default="false" doc="the images are raw: rectify them from camera_info" />
  <arg name="nodelets" default="true" doc="stereo and mapper as nodelets in one manager" />
  <arg name="resolution" default="0.25" doc="map voxel size [m]" />
  <arg name="exit_at_end" default="false" doc="stop the launch when the bag has played" />
  <arg name="input_queue" default="50"
       doc="stereo_node's ~input_queue_size and ~queue_size: frames held while the matcher is busy (the player does not wait for it; 2 s at 25 Hz)" />
  <arg name="save_directory" default=""
       doc="where save_map may write (and below); empty: $ROS_HOME (~/.ros)" />

  <param name="/use_sim_time" value="true" />

  <node unless="$(arg exit_at_end)" pkg="rosbag" type="play" name="play" output="screen"
        args="$(eval '--clock --quiet --wait-for-subscribers --rate ' + str(arg('rate')) + ' ' + arg('bag') + ' --topics /tf /tf_static ' + arg('camera').rstrip('/') + '/left/' + arg('image') + ' ' + arg('camera').rstrip('/') + '/right/' + arg('image') + ' ' + arg('camera').rstrip('/') + '/left/camera_info ' + arg('camera').rstrip('/') + '/right/camera_info ' + arg('camera').rstrip('/') + '/exposure_info')" />
  <!-- exit_at_end: when the bag is over, end the launch as Ctrl-C does (a
       required node ending is reported as a failure). -->
  <node if="$(arg exit_at_end)" pkg="hdr_stereo" type="end_launch_after.py" name="play"
        output="screen" args="$(eval 'rosrun rosbag play --clock --quiet --wait-for-subscribers --rate ' + str(arg('rate')) + ' ' + arg('bag') + ' --topics /tf /tf_static ' + arg('camera').rstrip('/') + '/left/' + arg('image') + ' ' + arg('camera').rstrip('/') + '/right/' + arg('image') + ' ' + arg('camera').rstrip('/') + '/left/camera_info ' + arg('camera').rstrip('/') + '/right/camera_info ' + arg('camera').rstrip('/') + '/exposure_info')" />

  <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="replay_manager" args="manager"
        output="screen" required="true" />
  <group ns="$(arg camera)">
    <group ns="stereo_node">
      <param name="rectify" value="$(arg rectify)" />
      <!-- rosbag play publishes at the bag's pace whatever the matcher's: on a
           loaded machine a one-message input queue lost runs of pairs. -->
      <param name="input_queue_size" value="$(arg input_queue)" />
      <param name="queue_size" value="$(arg input_queue)" />
    </group>
    <node unless="$(arg nodelets)" pkg="hdr_stereo" type="stereo_node" name="stereo_node"
          output="screen">
      <remap from="left/image_rect" to="left/$(arg image)" unless="$(arg rectify)" />
      <remap from="right/image_rect" to="right/$(arg image)" unless="$(arg rectify)" />
      <remap from="left/image_raw" to="left/$(arg image)" if="$(arg rectify)" />
      <remap from="right/image_raw" to="right/$(arg image)" if="$(arg rectify)" />
    </node>
    <node if="$(arg nodelets)" pkg="nodelet" type="nodelet" name="stereo_node"
          args="load hdr_stereo/stereo /replay_manager" output="screen">
      <remap from="left/image_rect" to="left/$(arg image)" unless="$(arg rectify)" />
      <remap from="right/image_rect" to="right/$(arg image)" unless="$(arg rectify)" />
      <remap from="left/image_raw" to="left/$(arg image)" if="$(arg rectify)" />
      <remap from="right/image_raw" to="right/$(arg image)" if="$(arg rectify)" />
    </node>
  </group>
  <include file="$(find hdr_stereo)/launch/mapper.launch">
    <arg name="camera" value="$(arg camera)" />
    <arg name="resolution" value="$(arg resolution)" />
    <arg name="save_directory" value="$(arg save_directory)" />
    <arg name="manager" value="/replay_manager" if="$(arg nodelets)" />
  </include>
</launch>
