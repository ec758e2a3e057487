#!/usr/bin/env python3
# Check of a whole pipeline started from the shipped launch files
# (test/vehicle_launch.test, test/launch_files_together.test): images,
# disparity, points2 and a map arrive in one namespace, the map is in
# ~world_frame, and tf holds ~world_frame -> ~base_frame -> ~camera_frame with
# the mount on /tf_static.
#   ~namespace      the namespace of every topic (e.g. /stereo)
#   ~world_frame, ~base_frame, ~camera_frame
#   ~manager        if set: the one nodelet manager publishing every output
#   ~timeout        s of wall time for the first map
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
import tf2_ros
import yaml
from hdr_stereo.msg import MapStats
from sensor_msgs.msg import Image, PointCloud2
from stereo_msgs.msg import DisparityImage
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray


class PipelineLaunchTest(unittest.TestCase):
    def setUp(self):
        self.ns = rospy.get_param("~namespace").rstrip("/")
        self.world = rospy.get_param("~world_frame")
        self.base = rospy.get_param("~base_frame")
        self.camera = rospy.get_param("~camera_frame")
        self.manager = rospy.get_param("~manager", "")
        self.timeout = rospy.get_param("~timeout", 60.0)
        self.lock = threading.Lock()
        self.last = {}
        self.static = []
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(60.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

    def keep(self, name):
        def callback(msg):
            with self.lock:
                self.last[name] = msg
        return callback

    def on_static(self, msg):
        with self.lock:
            self.static.extend(msg.transforms)

    def got(self, name):
        with self.lock:
            return self.last.get(name)

    def publishers(self, topic):
        state = rosgraph.Master(rospy.get_name()).getSystemState()
        for name, nodes in state[0]:
            if name == topic:
                return sorted(nodes)
        return []

    def test_images_disparity_points_and_map_through_tf(self):
        topics = {"image": ("/left/image_raw", Image), "disparity": ("/disparity", DisparityImage),
                  "points": ("/points2", PointCloud2), "map": ("/map_stats", MapStats),
                  "voxels": ("/occupied_cells_vis_array", MarkerArray)}
        for name, (topic, kind) in topics.items():
            rospy.Subscriber(self.ns + topic, kind, self.keep(name))
        rospy.Subscriber("/tf_static", TFMessage, self.on_static)
        wall_end = time.time() + self.timeout
        while not rospy.is_shutdown() and time.time() < wall_end:
            # Every topic asserted below, not just the map: the mapper's first
            # cloud can make the map before a points2 reaches this node.
            stats = self.got("map")
            if (stats is not None and stats.occupied_voxels > 0 and
                    all(self.got(name) is not None for name in topics)):
                break
            time.sleep(0.1)
        for name, (topic, _) in topics.items():
            self.assertIsNotNone(self.got(name), "nothing on %s%s in %.0f s" %
                                 (self.ns, topic, self.timeout))
        stats = self.got("map")
        self.assertGreater(stats.occupied_voxels, 0, "the map stayed empty")
        self.assertEqual(stats.header.frame_id, self.world)
        self.assertEqual(self.got("disparity").header.frame_id, self.camera)
        self.assertEqual(self.got("points").header.frame_id, self.camera)
        self.assertTrue(any(m.header.frame_id == self.world for m in self.got("voxels").markers))

        # tf: world -> base -> camera, the mount latched on /tf_static.
        parents = yaml.safe_load(self.tf_buffer.all_frames_as_yaml()) or {}
        self.assertEqual(parents.get(self.camera, {}).get("parent"), self.base, parents)
        self.assertEqual(parents.get(self.base, {}).get("parent"), self.world, parents)
        with self.lock:
            mounts = [t for t in self.static
                      if t.header.frame_id == self.base and t.child_frame_id == self.camera]
        self.assertEqual(len(mounts), 1, "the mount on /tf_static: %s" % self.static)
        # A cloud published after this node had listened to tf all along: the
        # first ones can be stamped before the listener's earliest transform,
        # which no buffer can look up (extrapolation into the past).
        first = self.got("points").header.stamp
        wall_end = time.time() + self.timeout
        while (not rospy.is_shutdown() and time.time() < wall_end and
               self.got("points").header.stamp <= first):
            time.sleep(0.05)
        stamp = self.got("points").header.stamp
        self.assertGreater(stamp, first, "no points2 after the first in %.0f s" % self.timeout)
        self.tf_buffer.lookup_transform(self.world, self.camera, stamp, rospy.Duration(5.0))

        # One namespace; with a manager, one process publishing every output.
        for name, (topic, _) in topics.items():
            publishers = self.publishers(self.ns + topic)
            self.assertEqual(len(publishers), 1, "%s%s: %s" % (self.ns, topic, publishers))
            self.assertTrue(publishers[0].startswith(self.ns + "/"), publishers)
            if self.manager:
                self.assertEqual(publishers, [self.manager], topic)


if __name__ == "__main__":
    rospy.init_node("pipeline_launch_check")
    rostest.rosrun("hdr_stereo", "pipeline_launch_check", PipelineLaunchTest)
