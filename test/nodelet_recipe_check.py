#!/usr/bin/env python3
# The nodelet recipe of doc/vehicle.md run as typed (test/nodelet_recipe.test):
# the block after the line "<!-- nodelet recipe" is run line by line by bash
# on this master, then the check waits for disparity, points2 and a map and
# asserts one publisher per topic (ours or image_proc's, never both).
#   ~doc      the markdown file holding the recipe
#   ~timeout  s of wall time for the map
import os
import signal
import sys
import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from hdr_stereo.msg import MapStats
from sensor_msgs.msg import PointCloud2
from stereo_msgs.msg import DisparityImage

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "tools"))
from process_group import start_group, stop_group  # noqa: E402

MARK = "<!-- nodelet recipe"


def recipe(path):
    lines = open(path).read().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(MARK)) + 1
    block = []
    for line in lines[start:]:
        if not line.startswith("    "):
            break
        block.append(line[4:])
    return block


class NodeletRecipeTest(unittest.TestCase):
    def test_recipe_gives_one_publisher_per_topic(self):
        block = recipe(rospy.get_param("~doc"))
        self.assertGreater(len(block), 2, "no recipe block in %s" % rospy.get_param("~doc"))
        got = {}
        lock = threading.Lock()

        def keep(name):
            def callback(msg):
                with lock:
                    got[name] = msg
            return callback
        rospy.Subscriber("/stereo/disparity", DisparityImage, keep("disparity"))
        rospy.Subscriber("/stereo/points2", PointCloud2, keep("points2"))
        rospy.Subscriber("/stereo/map_stats", MapStats, keep("map"))

        # As typed, in one shell, in a process group of its own; stopped with
        # SIGTERM (a non-interactive shell's background jobs ignore SIGINT),
        # which roslaunch takes as Ctrl-C.
        shell = start_group(["bash", "-c", "\n".join(block) + "\nwait\n"])
        try:
            timeout = rospy.get_param("~timeout", 90.0)
            end = time.time() + timeout
            while time.time() < end and not rospy.is_shutdown():
                with lock:
                    done = "disparity" in got and "points2" in got and \
                        "map" in got and got["map"].occupied_voxels > 0
                if done:
                    break
                time.sleep(0.2)
            with lock:
                for name in ("disparity", "points2", "map"):
                    self.assertIn(name, got, "no /stereo/%s within %.0f s of the recipe" %
                                  (name, timeout))
            time.sleep(2.0)  # every publisher of the recipe registered
            publishers = rosgraph.Master(rospy.get_name()).getSystemState()[0]
            # (A manager's bond topic has every loader of it as a publisher, by design.)
            several = {topic: nodes for topic, nodes in publishers
                       if topic != "/rosout" and not topic.endswith("/bond") and len(nodes) > 1}
            self.assertEqual(several, {}, "topics with more than one publisher")
            mine = dict(publishers)
            for topic in ("/stereo/left/image_rect", "/stereo/disparity", "/stereo/points2"):
                self.assertEqual(mine.get(topic), ["/stereo_manager"], topic)
        finally:
            stop_group(shell, signal.SIGTERM)


if __name__ == "__main__":
    rospy.init_node("nodelet_recipe_check")
    rostest.rosrun("hdr_stereo", "nodelet_recipe_check", NodeletRecipeTest)
