# Result of one exposure limit probe, published by camera_node after each probe.
std_msgs/Header header            # stamp: time the probe finished

float64[] probe_settings          # settings probed, ascending [0..100]
uint32[] valid_counts             # N, valid disparities at each probe setting [pixels]
bool[] sample_received            # false where no N arrived in time for that setting
float64 threshold_fraction        # threshold as a fraction of the best N [0..1]
uint32 threshold_count            # the threshold in pixels (fraction x best N) [pixels]
float64 limit_min                 # chosen lower limit Emin [0..100]
float64 limit_max                 # chosen upper limit Emax [0..100]
bool limits_updated               # false: samples missing or late, previous limits kept
bool fell_back_to_full_range      # true: no setting reached the threshold
string status                     # human-readable outcome of the probe
string limits_mode                # "paper" or "adaptive"
float64[] cycle_settings          # adaptive: the nE settings chosen for coverage, ascending [0..100]
uint32 covered_count              # adaptive: valid pixels their probe frames cover together [pixels]
