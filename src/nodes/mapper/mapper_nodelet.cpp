// hdr_stereo/mapper: mapper_node as a nodelet; points2 from the stereo nodelet
// in the same manager arrives as a shared pointer, without serialisation.
// Callbacks run on the manager's single-threaded queue for this nodelet, the
// integration on the Mapper's own thread, as in mapper_node.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"
#include "mapper.h"

namespace hdr_stereo_ros {

class MapperNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    keepFrameBuffersMapped();
    try {
      mapper_ = std::make_unique<Mapper>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const ParameterError& error) {
      NODELET_FATAL("%s", error.what());
      throw;
    } catch (const hdr_stereo::mapping::MapFileError& error) {
      NODELET_FATAL("parameter ~map_file: %s", error.what());
      throw;
    }
  }

  std::unique_ptr<Mapper> mapper_;
};

}  // namespace hdr_stereo_ros

PLUGINLIB_EXPORT_CLASS(hdr_stereo_ros::MapperNodelet, nodelet::Nodelet)
