#!/usr/bin/env python3
"""make_dir_then: makes a folder, then runs a command in this process's place,
as a node of a launch file whose output folder another node may not have made
yet (rosbag record fails on a missing folder).
    <node pkg="hdr_stereo" type="make_dir_then.py" name="record"
          args="$(arg output_dir) rosrun rosbag record -O $(arg output_dir)/run.bag /clock ..." />
roslaunch's arguments (__name:=, __log:=) go to the command, so that it runs
under the launch file's node name."""
import os
import sys


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    os.makedirs(argv[1], exist_ok=True)
    os.execvp(argv[2], argv[2:])
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
