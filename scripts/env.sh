# Sourced by the scripts: an environment in which catkin and ROS work the same
# on a developer's machine, in CI and in a fresh Debian root.
# Debian's catkin is for /usr/bin/python3; a pyenv python3 earlier in PATH
# would hide catkin_pkg.
export PATH="/usr/bin:/bin:$PATH"
# A hostname that does not resolve breaks ROS networking; the loopback always does.
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://localhost:11311}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-${HDR_STEREO_BUILD_DIR:-/tmp}/ros_log}"
