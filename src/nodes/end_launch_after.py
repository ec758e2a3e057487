#!/usr/bin/env python3
"""end_launch_after: runs a command (e.g. rosbag play) as a node of a launch
file, and when the command is over ends the roslaunch run as Ctrl-C does
(SIGINT to roslaunch), so that the launch stops without roslaunch's
"REQUIRED process has died!" report of a required node that finished its job.
Exits with the command's status.
    <node pkg="hdr_stereo" type="end_launch_after.py" name="play"
          args="rosbag play --clock run.bag" />
roslaunch's own arguments (__name:=, __log:=) are not passed to the command."""
import os
import signal
import subprocess
import sys


def parent_is_roslaunch():
    try:
        with open("/proc/%d/cmdline" % os.getppid(), "rb") as f:
            args = f.read().split(b"\0")
    except OSError:
        return False
    return any(os.path.basename(a) == b"roslaunch" for a in args)


def main(argv):
    command = [a for a in argv[1:] if not a.startswith("__")]
    if not command or command[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if command else 2
    child = subprocess.Popen(command)
    # Ctrl-C and roslaunch's SIGINT reach the command; wait for it either way.
    signal.signal(signal.SIGINT, lambda *_: child.send_signal(signal.SIGINT))
    signal.signal(signal.SIGTERM, lambda *_: child.send_signal(signal.SIGTERM))
    status = child.wait()
    if parent_is_roslaunch():
        os.kill(os.getppid(), signal.SIGINT)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv))
