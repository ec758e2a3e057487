# Statistics of the occupancy map, published by mapper_node after each cloud.
std_msgs/Header header             # stamp of the last integrated cloud, frame = world frame

float64 resolution_m               # voxel edge length [m]
uint64 occupied_voxels             # occupied leaves at map resolution (the paper's voxel fill) [voxels]
uint64 free_voxels                 # free leaves at map resolution [voxels]
uint64 memory_bytes                # memory used by the octree [bytes]
uint64 clouds_integrated           # clouds integrated since start or reset [clouds]
uint64 points_integrated           # points integrated since start or reset [points]
uint32 hit_voxels_last_cloud       # hit voxels of the last cloud [voxels]
float64 insertion_time_s           # wall time to integrate the last cloud [s]
string sensor_model                # the last cloud's sensor model: depth or constant ("" before one)
float64 max_range_m                # the last cloud's range beyond which points were no hits [m]
uint64 clouds_dropped              # clouds dropped (no tf within tf_timeout, bad fields) since start or reset [clouds]
string[] drop_reasons              # each reason seen since start or reset: tf, cloud
uint64[] drop_counts               # clouds dropped for drop_reasons[i] [clouds]
