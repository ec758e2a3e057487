"""Our stereo_node and Debian's stereo_image_proc/disparity nodelet on the same
bag: valid disparities per frame, agreement where both are valid, and CPU time
per frame of each process. Run through tools/compare_stereo_image_proc (it
sets up the environment); see there for the options."""

import argparse
import array
import os
import subprocess
import sys
import tempfile
import time

import rosbag
import rosgraph
import rospy
from stereo_msgs.msg import DisparityImage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from process_group import start_group, stop_group  # noqa: E402

TOPICS = ["left/image_rect", "right/image_rect", "left/camera_info", "right/camera_info",
          "exposure_info"]


def cpu_seconds(pid):
    """utime + stime of a process [s] (fields 14 and 15 of /proc/pid/stat)."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def start(command, log):
    return start_group(command, stdout=log, stderr=subprocess.STDOUT)


def stop(process):
    stop_group(process, timeout=10.0)


def record(args, bag, log):
    """A bag of rectified pairs: our sim camera's raw images, rectified by
    Debian's stereo_image_proc, with our stereo_node closing the exposure loop
    (as in test/interop_stereo_image_proc.test)."""
    launch = tempfile.NamedTemporaryFile("w", suffix=".launch", delete=False)
    launch.write("""<launch>
  <group ns="stereo">
    <node pkg="hdr_stereo" type="camera_node" name="camera" required="true">
      <param name="publish_rect" value="false" />
      <param name="rate_factor" value="%s" />
      <param name="scene" value="%s" />
    </node>
    <node pkg="stereo_image_proc" type="stereo_image_proc" name="stereo_image_proc" />
  </group>
  <node pkg="hdr_stereo" type="stereo_node" name="stereo" ns="loop">
    <remap from="left/image_rect" to="/stereo/left/image_rect" />
    <remap from="right/image_rect" to="/stereo/right/image_rect" />
    <remap from="left/camera_info" to="/stereo/left/camera_info" />
    <remap from="right/camera_info" to="/stereo/right/camera_info" />
    <remap from="exposure_info" to="/stereo/exposure_info" />
    <remap from="disparity_stats" to="/stereo/disparity_stats" />
  </node>
</launch>
""" % (args.rate_factor, args.scene))
    launch.close()
    pipeline = start(["roslaunch", "--wait", launch.name], log)
    time.sleep(8.0)  # nodes up, exposure settled
    recorder = start(["rosbag", "record", "-O", bag, "--duration=%g" % args.duration] +
                     ["/stereo/" + t for t in TOPICS], log)
    recorder.wait()
    stop(pipeline)
    os.unlink(launch.name)


def valid_values(msg):
    values = array.array("f")
    values.frombytes(bytes(msg.image.data))
    lo, hi = msg.min_disparity, msg.max_disparity
    return values, [lo <= v <= hi for v in values]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--bag", help="bag with /stereo/{left,right}/{image_rect,camera_info} "
                        "(default: record one from the sim camera)")
    parser.add_argument("--duration", type=float, default=20.0, help="seconds to record")
    parser.add_argument("--rate-factor", type=float, default=0.4,
                        help="sim camera speed while recording (x real time)")
    parser.add_argument("--scene", default="industrial_street")
    parser.add_argument("--play-rate", type=float, default=0.5,
                        help="bag playback rate (slow enough that neither drops frames)")
    parser.add_argument("--stereo-node", required=True)
    parser.add_argument("--keep", action="store_true", help="keep the recorded bag")
    args = parser.parse_args()

    log = open(os.path.join(os.environ.get("ROS_LOG_DIR", "/tmp"),
                            "compare_stereo_image_proc.log"), "w")
    roscore = start(["roscore", "-p", os.environ["ROS_MASTER_URI"].rsplit(":", 1)[1]], log)
    master = rosgraph.Master("/compare_stereo_image_proc")
    for _ in range(300):
        try:
            master.getPid()
            break
        except Exception:  # not up yet
            time.sleep(0.1)
    time.sleep(1.0)  # roscore's rosout and run_id
    bag = args.bag
    try:
        if not bag:
            bag = tempfile.mktemp(suffix=".bag", prefix="compare_stereo_image_proc_")
            print("recording %g s from the sim camera into %s ..." % (args.duration, bag))
            record(args, bag, log)
        with rosbag.Bag(bag) as b:
            pairs = b.get_message_count("/stereo/left/image_rect")
        remaps = ["%s:=/stereo/%s" % (t, t) for t in TOPICS]
        theirs = start(["/usr/lib/nodelet/nodelet", "standalone", "stereo_image_proc/disparity",
                        "__name:=disparity", "__ns:=/sip"] + remaps, log)
        ours = start([args.stereo_node, "__name:=stereo", "__ns:=/ours"] + remaps, log)
        rospy.init_node("compare_stereo_image_proc", anonymous=True)
        got = {"sip": {}, "ours": {}}
        for name in got:
            rospy.Subscriber("/%s/disparity" % name, DisparityImage,
                             lambda m, n=name: got[n].__setitem__(m.header.stamp, m),
                             queue_size=50)
        time.sleep(3.0)  # subscriptions connected
        cpu0 = {"sip": cpu_seconds(theirs.pid), "ours": cpu_seconds(ours.pid)}
        player = start(["rosbag", "play", "-q", "-r", str(args.play_rate), bag], log)
        player.wait()
        time.sleep(3.0)  # the last frames through
        cpu1 = {"sip": cpu_seconds(theirs.pid), "ours": cpu_seconds(ours.pid)}
        stop(theirs)
        stop(ours)
    finally:
        stop(roscore)
        if bag and not args.bag and not args.keep and os.path.exists(bag):
            os.unlink(bag)

    common = sorted(set(got["sip"]) & set(got["ours"]))
    print("bag: %d pairs; disparities: stereo_image_proc %d, ours %d, same frames %d"
          % (pairs, len(got["sip"]), len(got["ours"]), len(common)))
    print("%-22s %12s %12s %12s %14s" % ("frame", "sip valid", "ours valid", "both valid",
                                         "mean |diff| px"))
    totals = [0, 0, 0, 0.0]
    for stamp in common:
        tv, tok = valid_values(got["sip"][stamp])
        ov, ook = valid_values(got["ours"][stamp])
        both = [i for i in range(len(tok)) if tok[i] and ook[i]]
        diff = sum(abs(tv[i] - ov[i]) for i in both)
        row = [sum(tok), sum(ook), len(both), diff]
        totals = [a + b for a, b in zip(totals, row)]
        print("%-22s %12d %12d %12d %14.4f" % (str(stamp.to_sec()), row[0], row[1], row[2],
                                               diff / len(both) if both else 0.0))
    if common:
        n = len(common)
        print("%-22s %12.0f %12.0f %12.0f %14.4f" % ("mean per frame", totals[0] / n,
                                                    totals[1] / n, totals[2] / n,
                                                    totals[3] / totals[2] if totals[2] else 0))
    for name, label in (("sip", "stereo_image_proc/disparity"), ("ours", "hdr_stereo stereo_node")):
        frames = len(got[name])
        cpu = cpu1[name] - cpu0[name]
        print("CPU %-28s %7.2f s for %3d frames = %6.1f ms per frame"
              % (label, cpu, frames, 1e3 * cpu / frames if frames else float("nan")))
    if got["sip"] and got["ours"]:
        ratio = ((cpu1["ours"] - cpu0["ours"]) / len(got["ours"])) / \
                ((cpu1["sip"] - cpu0["sip"]) / len(got["sip"]))
        print("ours / stereo_image_proc CPU per frame: %.2f" % ratio)
    return 0 if common else 1


if __name__ == "__main__":
    sys.exit(main())
