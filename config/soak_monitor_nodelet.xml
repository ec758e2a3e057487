<!-- scripts/soak's measuring nodelet (launch/soak.launch), apart from the
     pipeline's nodelet_plugins.xml: a test instrument, not part of the pipeline. -->
<library path="lib/libhdr_stereo_soak_monitor">
  <class name="hdr_stereo/soak_monitor" type="hdr_stereo_ros::soak::SoakMonitorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>soak_monitor: frames, latency, CPU and memory of a running pipeline, in its
      manager so that clouds arrive as pointers; ends the manager when done.</description>
  </class>
</library>
