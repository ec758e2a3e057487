# Sourced by the scripts: an environment in which catkin and ROS work the same
# on a developer's machine, in CI and in a fresh Debian root.
# Debian's catkin is for /usr/bin/python3; a pyenv python3 earlier in PATH
# would hide catkin_pkg.
export PATH="/usr/bin:/bin:$PATH"
# ROS needs a host name that resolves to this machine. The loopback always
# works; a minimal root may not even resolve "localhost", then use the address.
if [ -z "${ROS_HOSTNAME:-}${ROS_IP:-}" ]; then
  if getent hosts localhost >/dev/null 2>&1; then
    export ROS_HOSTNAME=localhost
  else
    export ROS_IP=127.0.0.1
  fi
fi
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://${ROS_HOSTNAME:-$ROS_IP}:11311}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-${HDR_STEREO_BUILD_DIR:-/tmp}/ros_log}"
