"""A child process in a process group of its own, and its stop: the signal
to the whole group (roslaunch, roscore and rosbag start children of their
own), a wait for the leader, then SIGKILL to the group if it did not end.
Imported by tools/compare_stereo_image_proc.py and the rostests' Python
checks (test/*_check.py), each with tools/ put on sys.path."""
import os
import signal
import subprocess


def start_group(command, **popen_args):
    """subprocess.Popen(command, **popen_args), the leader of a new session
    and so of a process group of its own."""
    return subprocess.Popen(command, start_new_session=True, **popen_args)


def _signal_group(process, signum):
    try:
        os.killpg(process.pid, signum)
    except ProcessLookupError:
        pass  # every process of the group has ended


def stop_group(process, signum=signal.SIGINT, timeout=20.0):
    """Sends `signum` to the group of `process` (started by start_group),
    waits up to `timeout` s for the leader to end, then kills the group."""
    _signal_group(process, signum)
    try:
        process.wait(timeout)
    except subprocess.TimeoutExpired:
        _signal_group(process, signal.SIGKILL)
        process.wait()
