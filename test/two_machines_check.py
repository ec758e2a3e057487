#!/usr/bin/env python3
# The two-machine split of doc/vehicle.md (test/two_machines.test): two
# roslaunch processes on this master, the vehicle (camera and stereo, at
# 127.0.0.2) and the base station (the mapper, at 127.0.0.3), loopback
# addresses standing for two machines. The map is made on the base station
# from clouds published on the vehicle, and saved there.
# The addresses are given as ROS_HOSTNAME, not ROS_IP: roscpp takes a ROS_IP
# of 127.* as "localhost only" and binds its sockets to 127.0.0.1 alone
# (ros_comm's transport.cpp, only_localhost_allowed_), so nothing would answer
# at 127.0.0.2 where it advertises itself. Advertised URIs are the same either
# way; on real machines (doc/vehicle.md) ROS_IP is the usual choice.
#   ~vehicle_args, ~base_args  extra roslaunch arguments (the simulator's)
#   ~timeout                   s of wall time for the map
import os
import sys
import tempfile
import threading
import time
import unittest
from urllib.parse import urlparse

import rosgraph
import rospy
import rostest
from hdr_stereo.msg import MapStats
from hdr_stereo.srv import SaveMap

sys.path.insert(0, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "tools"))
from process_group import start_group, stop_group  # noqa: E402

VEHICLE_IP, BASE_IP = "127.0.0.2", "127.0.0.3"


def launch(ip, args):
    env = dict(os.environ, ROS_HOSTNAME=ip)
    env.pop("ROS_IP", None)
    return start_group(["roslaunch", "hdr_stereo", "vehicle.launch"] + args, env=env)


class TwoMachinesTest(unittest.TestCase):
    def test_map_on_the_base_station_from_the_vehicle(self):
        master = rosgraph.Master(rospy.get_name())
        stats = []
        lock = threading.Lock()

        def on_stats(msg):
            with lock:
                stats.append(msg)
        rospy.Subscriber("/stereo/map_stats", MapStats, on_stats)
        vehicle = launch(VEHICLE_IP, ["mapper:=false"] + rospy.get_param("~vehicle_args", "").split())
        base = None
        try:
            time.sleep(2.0)
            base = launch(BASE_IP, ["camera_and_stereo:=false"] + rospy.get_param("~base_args", "").split())
            timeout = rospy.get_param("~timeout", 90.0)
            end = time.time() + timeout
            while time.time() < end and not rospy.is_shutdown():
                with lock:
                    if stats and stats[-1].occupied_voxels > 0:
                        break
                time.sleep(0.2)
            with lock:
                self.assertTrue(stats and stats[-1].occupied_voxels > 0,
                                "no map on /stereo/map_stats within %.0f s" % timeout)
                self.assertEqual(stats[-1].header.frame_id, "odom")

            def host(uri):
                return urlparse(uri).hostname
            self.assertEqual(host(master.lookupNode("/stereo/nodelet_manager")), VEHICLE_IP)
            self.assertEqual(host(master.lookupNode("/stereo/mapper")), BASE_IP)
            publishers, subscribers, _ = master.getSystemState()
            self.assertEqual(dict(publishers).get("/stereo/points2"), ["/stereo/nodelet_manager"])
            self.assertIn("/stereo/mapper", dict(subscribers).get("/stereo/points2", []))
            self.assertEqual(host(master.lookupService("/stereo/save_map")), BASE_IP)

            path = os.path.join(tempfile.mkdtemp(prefix="hdr_stereo_two_machines_"), "map.bt")
            rospy.wait_for_service("/stereo/save_map", 10.0)
            response = rospy.ServiceProxy("/stereo/save_map", SaveMap)(path)
            self.assertTrue(response.success, response.message)
            self.assertGreater(os.path.getsize(path), 0)
        finally:
            if base is not None:
                stop_group(base)
            stop_group(vehicle)


if __name__ == "__main__":
    rospy.init_node("two_machines_check")
    rostest.rosrun("hdr_stereo", "two_machines_check", TwoMachinesTest)
