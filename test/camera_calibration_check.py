#!/usr/bin/env python3
# The calibration path of doc/vehicle.md (test/camera_node_calibration.test),
# on the fake IIDC bus: with mode fixed every frame is exposed at one setting
# (the calibrator sees one exposure), the topics and services
# cameracalibrator.py uses are in the camera namespace, and its "commit"
# (set_camera_info per eye) writes the YAML files the camera_info URLs name,
# which the node then publishes.
#   ~namespace              the camera namespace (/stereo)
#   ~left_yaml, ~right_yaml the files the node's URLs point to
#   ~fixed_setting          the setting the launch file fixes
import os
import random
import threading
import time
import unittest

import rospy
import rostest
import yaml
from hdr_stereo.msg import ExposureInfo
from sensor_msgs.msg import CameraInfo, Image
from sensor_msgs.srv import SetCameraInfo


def calibration(width, height, fx, right):
    info = CameraInfo()
    info.width, info.height = width, height
    info.distortion_model = "plumb_bob"
    info.D = [0.01, -0.02, 0.0, 0.0, 0.0]
    cx, cy = width / 2.0, height / 2.0
    info.K = [fx, 0.0, cx, 0.0, fx, cy, 0.0, 0.0, 1.0]
    info.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.P = [fx, 0.0, cx, -fx * 0.09 if right else 0.0, 0.0, fx, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return info


class CalibrationTest(unittest.TestCase):
    def setUp(self):
        self.ns = rospy.get_param("~namespace").rstrip("/")
        self.lock = threading.Lock()
        self.exposures, self.images, self.infos = [], {}, {}

    def wait(self, condition, timeout):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if condition():
                    return True
            time.sleep(0.05)
        with self.lock:
            return condition()

    def test_fixed_exposure_topics_and_commit(self):
        def keep(store, key):
            def callback(msg):
                with self.lock:
                    store[key] = msg
            return callback
        rospy.Subscriber(self.ns + "/exposure_info", ExposureInfo,
                         lambda m: self.exposures.append(m))
        for eye in ("left", "right"):
            rospy.Subscriber("%s/%s/image_raw" % (self.ns, eye), Image, keep(self.images, eye))
            rospy.Subscriber("%s/%s/camera_info" % (self.ns, eye), CameraInfo,
                             keep(self.infos, eye))

        # One exposure for the calibrator: every frame fixed at the setting.
        self.assertTrue(self.wait(lambda: len(self.exposures) >= 30, 30.0), "no exposure_info")
        setting = rospy.get_param("~fixed_setting")
        with self.lock:
            frames = list(self.exposures[-20:])
        self.assertEqual({m.mode for m in frames}, {ExposureInfo.MODE_FIXED})
        self.assertEqual({round(m.commanded_setting, 6) for m in frames}, {setting})

        # cameracalibrator.py left:=NS/left/image_raw right:=NS/right/image_raw
        # left_camera:=NS/left right_camera:=NS/right
        self.assertTrue(self.wait(lambda: len(self.images) == 2, 10.0), "no images")
        fx = random.uniform(200.0, 400.0)
        width, height = self.images["left"].width, self.images["left"].height
        for eye in ("left", "right"):
            service = "%s/%s/set_camera_info" % (self.ns, eye)
            rospy.wait_for_service(service, 10.0)
            response = rospy.ServiceProxy(service, SetCameraInfo)(
                calibration(width, height, fx, eye == "right"))
            self.assertTrue(response.success, "%s: %s" % (service, response.status_message))

        # The YAML files the URLs name, in camera_info_manager's format.
        for eye in ("left", "right"):
            path = rospy.get_param("~%s_yaml" % eye)
            self.assertTrue(os.path.exists(path), path)
            with open(path) as f:
                data = yaml.safe_load(f)
            self.assertEqual((data["image_width"], data["image_height"]), (width, height))
            self.assertAlmostEqual(data["camera_matrix"]["data"][0], fx, places=4)
            self.assertEqual(data["distortion_model"], "plumb_bob")
        # ... and what the node publishes from then on.
        self.assertTrue(self.wait(lambda: all(
            abs(self.infos.get(eye, CameraInfo()).K[0] - fx) < 1e-4 for eye in ("left", "right")),
            10.0), "camera_info does not carry the committed calibration")
        self.assertLess(self.infos["right"].P[3], 0.0)


if __name__ == "__main__":
    rospy.init_node("camera_calibration_check")
    rostest.rosrun("hdr_stereo", "camera_calibration_check", CalibrationTest)
