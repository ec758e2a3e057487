#pragma once

// The scheduler: decides, frame by frame, which exposure setting to command
// next, interleaving the exposure cycle with the limit probe (bracket mode),
// or running one of the baselines (auto, fixed) or a sweep of settings for the
// N versus setting curve. It runs on frame stamps only, so it is the same on a
// real camera (wall time) and on the simulator (scene time), and a test can
// drive it with synthetic stamps.
//
// Timing model: a command issued after the frame stamped t is in force from the
// next frame (t + frame period); a frame is "settled" when its command has been
// in force for at least the settle time. A probe commands each probe setting,
// waits for the first settled frame (the probe sample), then commands the next:
// one probe takes probe_settings x (settle time + about one frame). The camera
// really exposes a frame at the last command issued at least its response
// delay before it; frames are labelled (role, cycle position) by that command,
// so that nE consecutive frames labelled 0 .. nE-1 are a full set.
//
// Where the cycle's settings come from (`limits`):
// - paper: the paper's limit probe (above): the probe waits out the settle time
//   after each setting, its frames are not merged, the nE settings are spaced
//   as the pattern says between the thresholded limits;
// - adaptive: with the response delay known, the probe commands its settings on
//   consecutive frames (a probe of 8 costs 8 frames, each labelled with the
//   setting it was really exposed at, merged as a set of its own); the cycle's
//   settings are chosen for coverage from the probe frames' valid masks
//   (coverage_prober.h); the probe runs every probe period and, sooner, when a
//   cycle setting's N falls by reprobe_drop from its recent level. With the
//   delay not known, the probe steps with the settle time as the paper's does;
// - full: the nE settings over the full range, never probed (the plain bracket).
//
// Files: the modes and configuration are scheduler_config.h; the frame loop,
// commands and cycle exposure_scheduler.cpp; the probe state machine (probes,
// samples, the adaptive choice, re-probes, frames missing) scheduler_probe.cpp.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/grey_world_controller.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/exposure/scheduler_config.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::exposure {

// What the scheduler knows about the frame just grabbed.
struct FrameLabel {
  // Role and cycle position of the command the frame is exposed at (the last
  // one issued a response delay before it).
  FrameRole role = FrameRole::kCycle;
  int cycle_index = 0;                      // position in the set of nE (cycle frames), 0 .. nE-1
  std::optional<double> effective_setting;  // that command's setting; empty before any
  std::optional<double> commanded_setting;  // the last command; empty before any
  // The last command had been in force for the settle time and, by the
  // response delay, is what the frame shows.
  bool settled = false;
  int n_exposures = 0;
  int sample_index = -1;   // >= 0: the probe (or sweep) sample of that setting index
  ExposureLimits limits;   // limits in force
  stereo::MergeTag merge;  // how the frame joins the merge (stereo_node, experiments)
};

struct FramePlan {
  FrameLabel frame;
  std::optional<double> command;  // setting to command now, for the following frames
};

class ExposureScheduler {
 public:
  // Throws std::invalid_argument if the config does not validate.
  ExposureScheduler(const SchedulerConfig& config, double frame_period_s, double span_db);

  // New parameters (dynamic_reconfigure). A running probe or sweep restarts if
  // its parameters or the mode change; limits are kept.
  void configure(const SchedulerConfig& config);
  const SchedulerConfig& config() const { return config_; }

  // Once per grabbed frame, in stamp order. `mean_level`: the frame's mean grey
  // level as a fraction of full scale (used by auto mode).
  FramePlan onFrame(double stamp_s, double mean_level = 0.0);

  // N of the frame stamped `stamp_s` (from the stereo node); true if it was a
  // probe sample that was waiting for it.
  bool onValidCount(double stamp_s, uint32_t valid_count);
  // The same with the frame's valid mask, which the adaptive probe needs (null:
  // none sent; the sample then counts as missing for the coverage choice).
  bool onValidity(double stamp_s, uint32_t valid_count, const stereo::ValidMask* mask);
  // True while a probe sample frame has been taken whose N has not arrived.
  bool awaitingValidCount() const;
  // True while the probe sample stamped `stamp_s` waits for its N.
  bool awaitingValidCount(double stamp_s) const;

  // The frame just planned (stamped `stamp_s`) was exposed at `shown_setting`,
  // not at the setting the plan labels it with: the camera did not take a
  // command. The label is corrected (the setting it really had, not merged),
  // a probe sample on it is undone, and the command is sent again when no
  // newer one supersedes it (plan->command).
  void onExposureNotTaken(double stamp_s, double shown_setting, FramePlan* plan);
  // The frame just planned was taken mid-transition (exposure_transition.h:
  // eyes or shutter and gain apart): labelled as onExposureNotTaken labels
  // it (the left eye's setting, not merged, a probe sample on it undone), but
  // the command is neither counted as not taken nor sent again: the camera
  // is taking it.
  void onFrameInTransition(double stamp_s, double shown_setting, FramePlan* plan);

  // The outcome of the latest finished probe, once.
  std::optional<ProbeResult> takeProbeResult();
  const ExposureLimits& limits() const { return limits_; }
  // The adaptive cycle's settings, ascending (empty: spaced between the limits).
  const std::vector<double>& cycleSettings() const { return cycle_settings_; }
  bool probing() const { return probe_.active; }
  // Probes started early because a cycle setting's N dropped (adaptive).
  int reprobesOnDrop() const { return reprobes_on_drop_; }
  // Probes restarted because frames were missing (a gap in the stamps, or a
  // frame not at its probe setting): see onFrame's gap handling in the .cpp.
  int probeRestarts() const { return probe_restarts_; }
  // Commands the camera did not take (onExposureNotTaken), each counted once.
  int commandsNotTaken() const { return commands_not_taken_; }

 private:
  struct Probe {
    bool active = false;      // commanding probe settings
    bool evaluating = false;  // all samples taken, waiting for their N
    std::vector<double> settings;
    size_t next = 0;  // index of the setting being settled
    std::vector<std::optional<double>> sample_stamps;
    std::vector<std::optional<uint32_t>> counts;
    std::vector<std::optional<stereo::ValidMask>> masks;  // adaptive
    double finished_s = 0.0;   // when the last sample frame was (or is due to be) grabbed
    bool consecutive = false;  // adaptive with a known delay: one frame per setting
    int id = 0;
    int restarts = 0;  // times this probe started again after missing frames
    // Consecutive probe: settings whose frame showed another exposure, to be
    // commanded again after the others; how many were.
    std::deque<size_t> retakes;
    int retaken = 0;
  };

  // Frames missing between the last frame and the one stamped `stamp_s`.
  int missedFrames(double stamp_s);
  // A probe that lost frames to a gap: restarted, or finished saying so.
  void onGap(double stamp_s, int missed);
  // onExposureNotTaken and onFrameInTransition; `not_taken`: count and resend.
  void relabel(double stamp_s, double shown_setting, bool not_taken, FramePlan* plan);
  void restartProbe();
  void noteRestarts();  // the finished probe's restarts, in its result

  void command(double setting, FrameRole role, int cycle_index, double stamp_s, FramePlan* plan,
               stereo::MergeTag merge = stereo::MergeTag::group(), int setting_index = -1);
  void startProbe(const std::vector<double>& settings);
  void adaptiveFrame(double stamp_s, FramePlan* plan);
  void evaluateAdaptive();
  void trackCycleCount(double stamp_s, uint32_t valid_count);
  // Probe or sweep: records the sample and commands the next setting; returns
  // false once every setting is sampled.
  bool advanceProbe(double stamp_s, bool settled, FramePlan* plan, FrameRole role);
  void commandCycle(double stamp_s, FramePlan* plan);
  void finishEvaluation(double stamp_s, bool force);

  SchedulerConfig config_;
  double frame_period_s_;
  double span_db_;
  double tolerance_s_;  // stamps closer than this are the same frame [s]
  GreyWorldController grey_world_;
  CyclePattern pattern_;
  ExposureLimits limits_;

  struct Command {
    double issued_after_s;  // stamp of the frame after which it was issued
    double setting;
    FrameRole role;
    int cycle_index;
    stereo::MergeTag merge;
    int probe_id;         // the probe it belongs to (probe commands)
    uint64_t generation;  // the adaptive settings it was chosen from (cycle commands)
    int setting_index;    // which of the nE settings (cycle commands), else -1
  };
  const Command* effectiveAt(double stamp_s) const;
  void planSet(bool new_set);

  std::optional<double> commanded_;
  double command_in_force_s_ = 0.0;  // stamp from which the command applies
  FrameRole commanded_role_ = FrameRole::kCycle;
  std::deque<Command> commands_;  // recent commands, oldest first

  uint64_t cycle_step_ = 0;
  std::optional<double> next_probe_s_;  // empty: probe at the next frame
  Probe probe_;
  std::optional<ProbeResult> result_;

  // Adaptive: the cycle's settings, the ones chosen by the last probe (applied
  // at the next set boundary), and the recent N at each cycle index.
  std::vector<double> cycle_settings_;
  std::optional<std::vector<double>> pending_settings_;
  // The choice's exploring slot (the index of CoverageChoice::exploring_setting
  // in its settings, and explored), applied with its settings, and the set
  // being commanded: its settings ascending, each with the index of the chosen
  // setting it stands for (-1: an explored setting, whose N judges no chosen
  // setting's level).
  struct Exploration {
    size_t slot = 0;
    std::vector<double> explored;
  };
  struct SetSlot {
    double setting;
    int chosen_index;
  };
  Exploration exploration_, pending_exploration_;
  std::vector<SetSlot> set_slots_;
  uint64_t sets_of_choice_ = 0;  // sets begun since the settings' generation began
  uint64_t set_generation_ = ~0ull;
  uint64_t generation_ = 0;
  int next_probe_id_ = 1;
  bool reprobe_requested_ = false;
  // The probed setting that matched most pixels at the last adaptive probe:
  // the next consecutive probe takes a second frame there (re-draw rate).
  std::optional<double> redraw_setting_;
  // The running probe was started on a drop: until its choice applies, the
  // cycle runs over the full range.
  bool stale_settings_ = false;
  int reprobes_on_drop_ = 0;
  std::optional<double> last_frame_s_;  // stamp of the last frame, to see gaps
  int probe_restarts_ = 0;
  int commands_not_taken_ = 0;
  std::optional<double> last_not_taken_s_;  // issue stamp of the last command not taken
  struct FrameRecord {
    double stamp_s;
    FrameRole role;
    int setting_index;
    uint64_t generation;
  };
  std::deque<FrameRecord> recent_frames_;     // to place a late N
  std::vector<std::deque<uint32_t>> levels_;  // per setting index, the last kLevelSets N
};

}  // namespace hdr_stereo::exposure
