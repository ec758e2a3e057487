<!-- The pipeline's nodelets (rospack plugins --attrib=plugin nodelet). Each is
     the node of the same name in a nodelet manager: same parameters, topics. -->
<library path="lib/libhdr_stereo_nodelets">
  <class name="hdr_stereo/camera" type="hdr_stereo_ros::CameraNodelet"
         base_class_type="nodelet::Nodelet">
    <description>camera_node: the HDR stereo camera driver (sim or dc1394 backend) with
      exposure bracketing and limit probing.</description>
  </class>
  <class name="hdr_stereo/stereo" type="hdr_stereo_ros::StereoNodelet"
         base_class_type="nodelet::Nodelet">
    <description>stereo_node: SAD block matching with texture confidence; a drop-in for
      stereo_image_proc/disparity and point_cloud2.</description>
  </class>
  <class name="hdr_stereo/mapper" type="hdr_stereo_ros::MapperNodelet"
         base_class_type="nodelet::Nodelet">
    <description>mapper_node: fuses points2 into a log-odds OctoMap through tf2.</description>
  </class>
</library>
