#pragma once

// Ending a roslaunch run from one of its nodes, as Ctrl-C does: SIGINT to the
// roslaunch process that started the node, which then stops every node and
// exits quietly. A node marked required="true" ends the run too, but roslaunch
// reports that as a failure ("REQUIRED process [...] has died!") even when
// the node finished its job.

namespace hdr_stereo_ros {

// Sends SIGINT to the parent process if it is roslaunch; true if it did. When
// the node was not started by roslaunch (rostest, a shell), nothing is sent.
bool endParentLaunch();

}  // namespace hdr_stereo_ros
