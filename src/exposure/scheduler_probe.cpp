// The exposure scheduler's limit probe, apart from its frame loop and modes
// (exposure_scheduler.cpp): a probe's start, its samples and their N, the
// adaptive choice of the cycle's settings from them, the re-probe on a drop
// of N, and what frames missing do to a running probe.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdr_stereo/exposure/exposure_scheduler.h"

namespace hdr_stereo::exposure {
namespace {

// Sets of cycle N that make a setting's "recent level" (their mean): enough
// to smooth one noisy frame, few enough to follow the scene.
constexpr size_t kLevelSets = 4;
// Restarts of one probe after missing frames before it stops restarting: a
// camera losing frames that often would otherwise never finish a probe.
constexpr int kMaxProbeRestarts = 3;

}  // namespace

void ExposureScheduler::startProbe(const std::vector<double>& settings) {
  probe_ = Probe{};
  probe_.active = true;
  probe_.settings = settings;
  probe_.sample_stamps.assign(settings.size(), std::nullopt);
  probe_.counts.assign(settings.size(), std::nullopt);
  probe_.masks.assign(settings.size(), std::nullopt);
  probe_.id = next_probe_id_++;
}

bool ExposureScheduler::advanceProbe(double stamp_s, bool settled, FramePlan* plan,
                                     FrameRole role) {
  const bool at_probe_setting =
      commanded_ && commanded_role_ == role && *commanded_ == probe_.settings[probe_.next];
  // The paper's probe frames are not merged; sweeps and settling adaptive probes are grouped.
  const stereo::MergeTag merge = role == FrameRole::kProbe && config_.limits == LimitsMode::kPaper
                                     ? stereo::MergeTag::none()
                                     : stereo::MergeTag::group();
  if (!at_probe_setting) {
    command(probe_.settings[probe_.next], role, 0, stamp_s, plan, merge);
    return true;
  }
  if (!settled) return true;
  plan->frame.sample_index = static_cast<int>(probe_.next);
  probe_.sample_stamps[probe_.next] = stamp_s;
  ++probe_.next;
  if (probe_.next == probe_.settings.size()) return false;
  command(probe_.settings[probe_.next], role, 0, stamp_s, plan, merge);
  return true;
}

void ExposureScheduler::adaptiveFrame(double stamp_s, FramePlan* plan) {
  if (!probe_.active) {
    const bool due =
        !next_probe_s_ || stamp_s + tolerance_s_ >= *next_probe_s_ || reprobe_requested_;
    // A probe starts with a set, so that it cuts no set short.
    if (!due || probe_.evaluating || pattern_.position(cycle_step_) != 0) {
      commandCycle(stamp_s, plan);
      return;
    }
    if (reprobe_requested_ && next_probe_s_ && stamp_s + tolerance_s_ < *next_probe_s_) {
      ++reprobes_on_drop_;
    }
    // A probe started on a drop: the cycle's settings no longer see what
    // they did, so the frames until its choice arrives (the response delay)
    // use the full range instead.
    stale_settings_ = reprobe_requested_;
    reprobe_requested_ = false;
    next_probe_s_ = stamp_s + config_.probe_period_s;
    std::vector<double> settings = probeSettings(config_.probe_settings);
    // One frame more, at the setting that matched most at the last probe: two
    // frames at one setting measure how often a frame finds a pixel it can
    // match (the re-draw rate the coverage choice weighs repeated frames by).
    // The first probe has no probe before it: its second frame is at the
    // middle of the range (the upper of the two middle probe settings), where
    // nothing known yet makes another setting likelier to see the scene, so
    // that the first choice is weighed by a measured rate like every later
    // one (on a drive it serves the first probe period, up to half a run). A
    // pair there with fewer than min_valid_count pixels gives no rate and the
    // set cover chooses; a pair at a weak setting measures its marginal
    // pixels' rate, lower than the scene's (doc/results/exposure_history.md).
    if (config_.response_delay_known) {
      settings.push_back(redraw_setting_ ? *redraw_setting_ : settings[settings.size() / 2]);
    }
    startProbe(settings);
    probe_.consecutive = config_.response_delay_known;
  }
  if (probe_.consecutive) {
    // One setting a frame; the response delay tells which frame shows which.
    // Then the settings whose frame showed another exposure, again.
    const int size = static_cast<int>(probe_.settings.size());
    int index = 0;
    if (probe_.next < probe_.settings.size()) {
      index = static_cast<int>(probe_.next++);
    } else {
      index = static_cast<int>(probe_.retakes.front());
      probe_.retakes.pop_front();
    }
    command(probe_.settings[index], FrameRole::kProbe, 0, stamp_s, plan,
            stereo::MergeTag::set(index, size));
    if (probe_.next == probe_.settings.size() && probe_.retakes.empty()) {
      probe_.active = false;
      probe_.evaluating = true;
      probe_.finished_s = stamp_s + config_.response_delay_s + frame_period_s_;
    }
    return;
  }
  if (!advanceProbe(stamp_s, plan->frame.settled, plan, FrameRole::kProbe)) {
    probe_.active = false;
    probe_.evaluating = true;
    probe_.finished_s = stamp_s;
    finishEvaluation(stamp_s, false);
    commandCycle(stamp_s, plan);
  }
}

void ExposureScheduler::evaluateAdaptive() {
  ProbeResult result;
  std::vector<CoverageSample> samples;
  std::vector<double> missing;
  for (size_t i = 0; i < probe_.settings.size(); ++i) {
    result.samples.push_back({probe_.settings[i], probe_.counts[i]});
    if (probe_.masks[i]) {
      samples.push_back({probe_.settings[i], &*probe_.masks[i]});
    } else {
      missing.push_back(probe_.settings[i]);
    }
  }
  result.threshold_fraction = 0.0;
  result.threshold_count = config_.min_valid_count;
  result.limits = limits_;
  std::ostringstream status;
  if (!missing.empty()) {
    status << "valid mask missing or late at " << missing.size() << " of " << probe_.settings.size()
           << " probe settings (";
    for (size_t i = 0; i < missing.size(); ++i) status << (i ? ", " : "") << missing[i];
    status << "); kept the cycle's settings";
    result.status = status.str();
    result.cycle_settings = cycle_settings_;
    stale_settings_ = false;
  } else {
    try {
      const CoverageChoice choice =
          chooseCoverageSettings(samples, config_.n_exposures, config_.min_valid_count);
      // The next probe's second frame: where this one matched most, the
      // choice's first pick (none if no setting had min_valid_count pixels).
      redraw_setting_.reset();
      if (!choice.covering.empty()) redraw_setting_ = choice.covering.front();
      result.limits_updated = true;
      result.fell_back_to_full_range = choice.fell_back_to_full_range;
      result.cycle_settings = choice.settings;
      result.covered_count = choice.covered_count;
      result.limits = {choice.settings.front(), choice.settings.back()};
      result.status = choice.status;
      limits_ = result.limits;
      pending_settings_ = choice.settings;
      // exploring_setting is one of the settings (a copy): its first place there.
      const size_t slot = static_cast<size_t>(
          std::find(choice.settings.begin(), choice.settings.end(), choice.exploring_setting) -
          choice.settings.begin());
      pending_exploration_ = {slot, choice.explored};
      result.explored = choice.explored;
    } catch (const std::invalid_argument& e) {
      result.status = std::string(e.what()) + "; kept the cycle's settings";
      result.cycle_settings = cycle_settings_;
      stale_settings_ = false;
    }
  }
  // Levels measured before this probe no longer judge what follows it.
  levels_.clear();
  ++generation_;
  result_ = std::move(result);
}

void ExposureScheduler::trackCycleCount(double stamp_s, uint32_t valid_count) {
  if (config_.limits != LimitsMode::kAdaptive || config_.mode != ExposureMode::kBracket ||
      config_.reprobe_drop <= 0.0 || probe_.active || probe_.evaluating) {
    return;
  }
  const auto frame = std::find_if(
      recent_frames_.rbegin(), recent_frames_.rend(),
      [&](const FrameRecord& r) { return std::abs(r.stamp_s - stamp_s) <= tolerance_s_; });
  if (frame == recent_frames_.rend() || frame->role != FrameRole::kCycle ||
      frame->generation != generation_ || frame->setting_index < 0 ||
      frame->setting_index >= config_.n_exposures) {
    return;
  }
  if (levels_.size() != static_cast<size_t>(config_.n_exposures)) {
    levels_.assign(config_.n_exposures, {});
  }
  auto& history = levels_[frame->setting_index];
  if (!history.empty()) {
    double level = 0.0;
    for (uint32_t n : history) level += n;
    level /= history.size();
    if (level >= std::max<double>(config_.min_valid_count, 1.0) &&
        valid_count < (1.0 - config_.reprobe_drop) * level) {
      reprobe_requested_ = true;
    }
  }
  history.push_back(valid_count);
  if (history.size() > kLevelSets) history.pop_front();
}

void ExposureScheduler::finishEvaluation(double stamp_s, bool force) {
  if (!probe_.evaluating) return;
  const bool complete = std::all_of(probe_.counts.begin(), probe_.counts.end(),
                                    [](const auto& n) { return n.has_value(); });
  if (!complete && !force && stamp_s < probe_.finished_s + config_.sample_timeout_s) return;
  if (config_.limits == LimitsMode::kAdaptive) {
    evaluateAdaptive();
    noteRestarts();
    probe_.evaluating = false;
    return;
  }
  std::vector<ProbeSample> samples;
  for (size_t i = 0; i < probe_.settings.size(); ++i) {
    samples.push_back({probe_.settings[i], probe_.counts[i]});
  }
  ProbeResult result =
      evaluateProbe(samples, config_.threshold_fraction, config_.min_valid_count, limits_);
  limits_ = result.limits;
  result_ = std::move(result);
  noteRestarts();
  probe_.evaluating = false;
}

void ExposureScheduler::noteRestarts() {
  if (!result_ || probe_.restarts == 0) return;
  result_->restarts = probe_.restarts;
  result_->status +=
      " (probe restarted " + std::to_string(probe_.restarts) + " time(s): frames missing)";
}

int ExposureScheduler::missedFrames(double stamp_s) {
  int missed = 0;
  if (last_frame_s_ && stamp_s - *last_frame_s_ > 1.5 * frame_period_s_) {
    const double periods = std::min((stamp_s - *last_frame_s_) / frame_period_s_, 1e9);
    missed = static_cast<int>(std::lround(periods)) - 1;
  }
  last_frame_s_ = stamp_s;
  return missed;
}

// A gap (frames that never came: dropped, a stall, a reconnect) in a running
// probe. The consecutive (adaptive) probe samples every frame, so a lost frame
// leaves a setting without its mask: it starts again. The settling probe
// samples the first settled frame of each setting, whichever arrives, so a
// short gap only delays it; a gap longer than sample_timeout (an N that late
// counts as missing) would join samples of different moments: it starts
// again. After kMaxProbeRestarts a settling probe completes across the gaps
// and a consecutive one is evaluated with what it has, which keeps the
// previous settings and says which masks are missing: never limits from
// partial data without saying so.
void ExposureScheduler::onGap(double stamp_s, int missed) {
  if (config_.mode != ExposureMode::kBracket || (!probe_.active && !probe_.evaluating)) return;
  if (probe_.consecutive) {
    const bool lost = std::any_of(probe_.sample_stamps.begin(), probe_.sample_stamps.end(),
                                  [](const auto& stamp) { return !stamp.has_value(); });
    if (!lost) return;
  } else if (!probe_.active || missed * frame_period_s_ <= config_.sample_timeout_s) {
    return;
  }
  if (probe_.restarts < kMaxProbeRestarts) {
    restartProbe();
  } else if (probe_.consecutive) {
    probe_.active = false;
    probe_.evaluating = true;
    finishEvaluation(stamp_s, true);
  }
}

void ExposureScheduler::restartProbe() {
  const std::vector<double> settings = probe_.settings;
  const int restarts = probe_.restarts + 1;
  const bool consecutive = probe_.consecutive;
  startProbe(settings);
  probe_.restarts = restarts;
  probe_.consecutive = consecutive;
  ++probe_restarts_;
}

}  // namespace hdr_stereo::exposure
