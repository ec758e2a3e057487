#!/usr/bin/env python3
# Check of test/stereo_nodelet_manager.test: disparities from our stereo
# nodelet on images rectified by image_proc/rectify, all in one manager.
import array
import sys
import threading
import unittest

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from stereo_msgs.msg import DisparityImage


class StereoNodeletManagerTest(unittest.TestCase):
    def setUp(self):
        self.manager = rospy.get_param("~manager")
        self.ns = rospy.get_param("~namespace")
        self.frames = []
        self.statuses = {}
        self.lock = threading.Lock()

    def on_diagnostics(self, msg):
        with self.lock:
            for status in msg.status:
                self.statuses[status.name] = status

    def on_disparity(self, msg):
        with self.lock:
            self.frames.append(msg)

    def publishers(self, topic):
        state = rosgraph.Master("/stereo_nodelet_manager_check").getSystemState()
        for name, nodes in state[0]:
            if name == topic:
                return sorted(nodes)
        return []

    def test_disparity_from_rectified_images_in_one_manager(self):
        rospy.Subscriber(self.ns + "/disparity", DisparityImage, self.on_disparity)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diagnostics)
        deadline = rospy.Time.now() + rospy.Duration(90.0)
        while not rospy.is_shutdown() and rospy.Time.now() < deadline:
            with self.lock:
                if len(self.frames) >= 15:
                    break
            rospy.sleep(0.1)
        with self.lock:
            frames = list(self.frames)
        self.assertGreaterEqual(len(frames), 15, "fewer than 15 disparity images in 90 s")
        # The camera runs auto exposure: its first frames, before the controller
        # has settled, may be badly exposed whatever the stereo chain does, so the
        # last three of the first fifteen are the ones judged.
        for msg in frames[-3:]:
            self.assertEqual(msg.image.encoding, "32FC1")
            d = array.array("f", bytes(msg.image.data))
            if sys.byteorder != "little":
                d.byteswap()
            self.assertEqual(len(d), msg.image.width * msg.image.height)
            valid = sum(1 for v in d if v >= msg.min_disparity)
            # A textured scene: well over a few percent of the pixels match.
            self.assertGreater(valid, 0.05 * len(d),
                               "only %d valid disparities of %d" % (valid, len(d)))
        # image_proc's rectify nodelets publish image_rect (the camera does
        # not), and our nodelet the disparity, both from inside the manager.
        for topic in ("/left/image_rect", "/right/image_rect", "/disparity"):
            self.assertEqual(self.publishers(self.ns + topic), [self.manager], topic)

        # The nodelet's /diagnostics, under its own name (not the manager's):
        # pairs come in and disparities go out.
        name = self.ns.strip("/") + "/stereo_node: stereo pairs"
        deadline = rospy.Time.now() + rospy.Duration(10.0)
        while rospy.Time.now() < deadline:
            with self.lock:
                status = self.statuses.get(name)
            if status is not None and status.level == DiagnosticStatus.OK:
                break
            rospy.sleep(0.2)
        with self.lock:
            names = sorted(self.statuses)
        self.assertIsNotNone(status, "no status %r in /diagnostics, only %s" % (name, names))
        self.assertEqual(status.level, DiagnosticStatus.OK, status.message)
        values = {v.key: v.value for v in status.values}
        self.assertGreater(float(values["input pair rate [Hz]"]), 0.0, values)
        self.assertGreater(float(values["disparity output rate [Hz]"]), 0.0, values)
        self.assertIn(self.ns.strip("/") + "/stereo_node: frame drops", names)


if __name__ == "__main__":
    rospy.init_node("stereo_nodelet_manager_check")
    rostest.rosrun("hdr_stereo", "stereo_nodelet_manager", StereoNodeletManagerTest)
