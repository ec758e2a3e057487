#!/usr/bin/env bash
# Runs rviz (arguments passed through) on a private Xvfb display with Mesa's
# software OpenGL, so rviz works on a machine without a screen or GPU. The
# display name goes to the parameter /rviz_under_xvfb/display, for screenshots.
# Whatever ends this script (rviz exiting, SIGINT/SIGTERM from roslaunch) ends
# rviz and Xvfb with it; the script exits with rviz's status.
set -uo pipefail

display_file=$(mktemp)
rviz_log=$(mktemp)
# -displayfd: Xvfb picks a free display number and writes it once it accepts clients.
# setsid: a SIGINT to roslaunch's process group reaches rviz, and Xvfb only after rviz ends.
setsid Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$display_file" 2>/dev/null &
xvfb_pid=$!
rviz_pid=""
cleanup() {
  [ -n "$rviz_pid" ] && kill -INT "$rviz_pid" 2>/dev/null && wait "$rviz_pid" 2>/dev/null
  kill "$xvfb_pid" 2>/dev/null
  wait "$xvfb_pid" 2>/dev/null
  rm -f "$display_file" "$rviz_log"
}
trap 'cleanup; exit 130' INT TERM

for _ in $(seq 100); do
  [ -s "$display_file" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || break
  sleep 0.1
done
if [ ! -s "$display_file" ]; then
  echo "rviz_under_xvfb: Xvfb did not start (is the xvfb package installed?)" >&2
  cleanup
  exit 1
fi
export DISPLAY=":$(head -n1 "$display_file")"
export LIBGL_ALWAYS_SOFTWARE=1
rosparam set /rviz_under_xvfb/display "$DISPLAY"

# rviz 1.14 with Ogre 1.12 on llvmpipe now and then (1 start in 21 on this
# loaded 2-core machine) segfaults while creating its OpenGL window, before it
# loads any config. Only that crash, recognised by the missing "OpenGL device"
# line, earns one more start; any later exit ends the script with rviz's status.
for attempt in 1 2; do
  : >"$rviz_log"
  rviz "$@" > >(tee -a "$rviz_log") 2>&1 &
  rviz_pid=$!
  wait "$rviz_pid"
  status=$?
  rviz_pid=""
  if [ "$attempt" -eq 1 ] && [ "$status" -eq 139 ] && ! grep -q "OpenGL device" "$rviz_log"; then
    echo "rviz_under_xvfb: rviz crashed (SIGSEGV) creating its OpenGL window; starting it again" >&2
    continue
  fi
  break
done
cleanup
exit "$status"
