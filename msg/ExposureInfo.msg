# Exposure state of one stereo frame. Published by camera_node with the same
# header stamp as the left/right images of that frame.
std_msgs/Header header

# Modes (the value of `mode`).
uint8 MODE_BRACKET=0   # cycling between the probed limits
uint8 MODE_PROBE=1     # frame taken during a limit probe
uint8 MODE_AUTO=2      # grey-world auto exposure (or the camera's own)
uint8 MODE_FIXED=3     # one fixed setting
uint8 MODE_SWEEP=4     # stepping through settings with settling

uint8 mode

# Exposure setting E on the package's exposure scale, 0..100 (dimensionless):
# 0 = shortest shutter at minimum gain, 100 = longest shutter at maximum gain,
# linear in log exposure (shutter first, then gain).
float64 commanded_setting   # last setting commanded before this frame [0..100]
float64 effective_setting   # setting this frame was actually exposed at [0..100]: the
                            # simulator's truth; on hardware the last command issued at least
                            # the camera's response delay before the frame
bool settled                # true when the frame is known to be exposed at commanded_setting:
                            # the command had been in force for the settle time (probe and
                            # sweep samples, fixed and auto after settling; never while cycling)

float64 shutter_s           # effective shutter time [s]
uint32 shutter_raw          # effective IIDC SHUTTER register value [raw counts]
float64 gain_db             # effective analog gain [dB]
uint32 gain_raw             # effective IIDC GAIN register value [raw counts]

uint32 cycle_index          # position in the exposure cycle [0..n_exposures-1]
uint32 n_exposures          # number of settings in the cycle (nE)
float64 limit_min           # current lower exposure limit Emin [0..100]
float64 limit_max           # current upper exposure limit Emax [0..100]

# How stereo_node merges this frame with others (stereo::MergeTag, the rule the
# experiments share). MERGE_BY_MODE (publishers before these fields): MODE_BRACKET
# frames are set members at cycle_index of n_exposures, MODE_PROBE frames are not
# merged, others are grouped.
uint8 MERGE_BY_MODE=0
uint8 MERGE_SET=1      # one of an exposure set: set_index of set_size (cycle, adaptive probe)
uint8 MERGE_GROUP=2    # merged with the ~merge_frames frames around it (auto, fixed, sweep)
uint8 MERGE_NONE=3     # not merged (the paper's probe frames)
uint8 MERGE_LOST=4     # set_index of set_size, but taken at another exposure (mid-transition,
                       # a command not taken): not merged; the set completes without it
uint8 merge
uint32 set_index            # position in its set [0..set_size-1]
uint32 set_size             # frames in its set

# Where the cycle's settings come from (camera_node ~limits).
uint8 LIMITS_PAPER=0        # the paper's limit probe, settings spaced between the limits
uint8 LIMITS_ADAPTIVE=1     # settings chosen for coverage, probes on consecutive frames
uint8 LIMITS_FULL=2         # the full range, never probed
uint8 limits_mode

# The camera's response delay the frame labels rest on: command to the first
# frame exposed with it.
uint8 DELAY_KNOWN=0         # the backend's own (the simulator), or configured (dc1394:
                            # ~shutter_delay_frames, ~gain_delay_frames)
uint8 DELAY_ASSUMED=1       # not configured: the backend's default; adaptive probes settle
uint8 DELAY_MEASURED=2      # measured by the backend at start (dc1394: ~measure_response_delay,
                            # both SHUTTER's and GAIN's delay found); until it is done, the
                            # frames say KNOWN or ASSUMED as above
float64 response_delay_s    # [s]
uint8 response_delay_source

# Whether the frame was taken mid-transition, from each eye's applied exposure
# as the backend reports it (exposure::checkFrameExposure: the dc1394 backend's
# read-back and embedded frame info of both cameras, the simulator's state).
# Such a frame is MERGE_LOST (a set member) or MERGE_NONE and samples no
# probe; effective_setting is the left eye's.
uint8 TRANSITION_NONE=0
uint8 TRANSITION_EYES_APART=1          # the eyes at different exposures: stereo_node drops it
uint8 TRANSITION_SHUTTER_GAIN_APART=2  # shutter and gain of different commands: matched, not merged
uint8 TRANSITION_NOT_AS_LABELLED=3     # both eyes at one exposure, another than the label's (a
                                       # read-back, dc1394): matched, not merged
uint8 transition
float64 right_effective_setting  # the right eye's applied exposure as a setting [0..100];
                                 # effective_setting where the backend reports one eye only
