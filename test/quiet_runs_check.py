#!/usr/bin/env python3
# Clean runs are quiet (test/quiet_runs.test): each launch file is started
# here as a user starts it, `roslaunch hdr_stereo <file> ...` on this master,
# after this node subscribed to /rosout, and the run fails on any message at
# WARN or above on /rosout or on the console, and on a red end ("REQUIRED
# process ... has died", "process has died"):
#   1. hdr_stereo_sim.launch record:=true to its end (exit_at_end, the default),
#   2. replay.launch exit_at_end:=true on the bag of run 1, to its end,
#   3. vehicle.launch backend:=sim until its first map, then Ctrl-C (SIGINT).
# Short runs on simulated time: shadow_obstacle, 2 s of scene at 320x240.
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from hdr_stereo.msg import MapStats
from rosgraph_msgs.msg import Log

LOUD = re.compile(r"^\[ ?(WARN|ERROR|FATAL)\]|REQUIRED process|process has died")
ANSI = re.compile(r"\x1b\[[0-9;]*m")


class Run:
    """One roslaunch in a process group of its own, its console kept."""

    def __init__(self, args):
        self.lines = []
        self.process = subprocess.Popen(["roslaunch", "hdr_stereo"] + args, stdout=subprocess.PIPE,
                                        stderr=subprocess.STDOUT, start_new_session=True,
                                        text=True, errors="replace")
        self.reader = threading.Thread(target=self.read, daemon=True)
        self.reader.start()

    def read(self):
        for line in self.process.stdout:
            self.lines.append(ANSI.sub("", line.rstrip()))

    def wait(self, timeout):
        try:
            return self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def interrupt(self):
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGINT)
        if self.wait(30.0) is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
        self.reader.join(5.0)

    def loud(self):
        return [line for line in self.lines if LOUD.search(line)]


class QuietRunsTest(unittest.TestCase):
    def setUp(self):
        self.rosout = []
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        self.dir = tempfile.mkdtemp(prefix="hdr_stereo_quiet_runs_")

    def on_log(self, msg):
        if msg.level >= Log.WARN and msg.name != rospy.get_name():
            self.rosout.append("%s: %s" % (msg.name, msg.msg))

    def assertQuiet(self, name, run):
        time.sleep(0.5)  # the last /rosout messages
        loud = run.loud() + ["(/rosout) " + m for m in self.rosout]
        self.assertEqual(loud, [], "%s logged at WARN or above, or ended red:\n%s\n--- console:\n%s"
                         % (name, "\n".join(loud), "\n".join(run.lines[-30:])))
        del self.rosout[:]

    def test_clean_runs_log_nothing_at_warn_or_above(self):
        # 1. The main job to its end, recording its camera topics.
        out = os.path.join(self.dir, "sim")
        run = Run(["hdr_stereo_sim.launch", "scene:=shadow_obstacle", "duration:=2",
                   "record:=true", "output_dir:=" + out])
        status = run.wait(150.0)
        run.interrupt()
        self.assertEqual(status, 0, "hdr_stereo_sim.launch did not end by itself with status 0 "
                         "(%s):\n%s" % (status, "\n".join(run.lines[-30:])))
        self.assertTrue(os.path.exists(os.path.join(out, "summary.md")), "no summary.md")
        self.assertQuiet("hdr_stereo_sim.launch", run)

        # 2. Its bag replayed to the end.
        stats = []
        sub = rospy.Subscriber("/map_stats", MapStats, stats.append)
        run = Run(["replay.launch", "bag:=" + os.path.join(out, "run.bag"), "exit_at_end:=true"])
        status = run.wait(120.0)
        run.interrupt()
        sub.unregister()
        self.assertEqual(status, 0, "replay.launch did not end by itself with status 0 (%s):\n%s"
                         % (status, "\n".join(run.lines[-30:])))
        self.assertTrue(stats and stats[-1].occupied_voxels > 0, "replay.launch made no map")
        self.assertQuiet("replay.launch", run)

        # 3. The vehicle launch on the simulator until it maps, then Ctrl-C.
        stats = []
        sub = rospy.Subscriber("/stereo/map_stats", MapStats, stats.append)
        run = Run(["vehicle.launch", "backend:=sim", "sim_time:=true", "scene:=shadow_obstacle"])
        end = time.time() + 90.0
        while time.time() < end and not (stats and stats[-1].occupied_voxels > 0):
            self.assertIsNone(run.process.poll(), "vehicle.launch ended:\n" +
                              "\n".join(run.lines[-30:]))
            time.sleep(0.2)
        run.interrupt()
        sub.unregister()
        self.assertTrue(stats and stats[-1].occupied_voxels > 0, "vehicle.launch made no map")
        self.assertQuiet("vehicle.launch (sim)", run)


if __name__ == "__main__":
    rospy.init_node("quiet_runs_check")
    rostest.rosrun("hdr_stereo", "quiet_runs_check", QuietRunsTest)
