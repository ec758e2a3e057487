# Statistics of one disparity image, published by stereo_node for every frame.
# The header stamp equals the stamp of the stereo pair it was computed from;
# camera_node matches probe frames by this stamp.
std_msgs/Header header

uint32 valid_count          # N: pixels with a valid disparity [pixels]
uint32 total_count          # pixels in the image [pixels]
float64 valid_fraction      # valid_count / total_count [0..1]
float64 mean_confidence     # mean texture confidence over all pixels [confidence units]
float64 mean_valid_confidence  # mean confidence over valid pixels [confidence units]
bool has_exposure           # true when an ExposureInfo with this stamp was seen
float64 exposure_setting    # effective exposure setting of the frame [0..100]
uint8 exposure_transition   # the frame's ExposureInfo.transition (TRANSITION_*; 0 without one)
float64 processing_time_s   # wall time of matching and statistics [s]
uint64 frames_dropped       # stereo pairs stereo_node dropped since start (all reasons) [frames]
string[] drop_reasons       # each reason seen: image, camera_info, opencv, matcher, unpaired,
                            # eyes_apart (ExposureInfo TRANSITION_EYES_APART: not matched)
uint64[] drop_counts        # pairs dropped for drop_reasons[i] since start [frames]
# Valid mask, sent for probe frames (ExposureInfo MODE_PROBE) and frames whose
# ExposureInfo had not arrived (has_exposure false), empty otherwise:
# camera_node chooses the settings whose valid pixels together cover most.
# Pixel i (row-major) is bit (i % 8) of byte i / 8; unused bits 0.
uint32 mask_width           # [pixels]; 0 when no mask
uint32 mask_height          # [pixels]
uint8[] valid_mask
