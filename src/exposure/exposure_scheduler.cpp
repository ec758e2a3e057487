#include "hdr_stereo/exposure/exposure_scheduler.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/exposure/scheduler_ranges.h"

namespace hdr_stereo::exposure {
namespace {

FrameRole roleOf(ExposureMode mode) {
  switch (mode) {
    case ExposureMode::kBracket:
      return FrameRole::kCycle;
    case ExposureMode::kAuto:
      return FrameRole::kAuto;
    case ExposureMode::kFixed:
      return FrameRole::kFixed;
    case ExposureMode::kSweep:
      return FrameRole::kSweep;
  }
  return FrameRole::kCycle;
}

// Sets of cycle N that make a setting's "recent level" (their mean): enough
// to smooth one noisy frame, few enough to follow the scene.
constexpr size_t kLevelSets = 4;
// Frames remembered to place an N that arrives late.
constexpr size_t kFrameMemory = 256;
// Restarts of one probe after missing frames before it stops restarting: a
// camera losing frames that often would otherwise never finish a probe.
constexpr int kMaxProbeRestarts = 3;

}  // namespace

std::optional<LimitsMode> parseLimitsMode(const std::string& name) {
  if (name == "paper") return LimitsMode::kPaper;
  if (name == "adaptive") return LimitsMode::kAdaptive;
  if (name == "full") return LimitsMode::kFull;
  return std::nullopt;
}

std::string limitsModeName(LimitsMode mode) {
  switch (mode) {
    case LimitsMode::kPaper:
      return "paper";
    case LimitsMode::kAdaptive:
      return "adaptive";
    case LimitsMode::kFull:
      return "full";
  }
  return "unknown";
}

std::optional<ExposureMode> parseExposureMode(const std::string& name) {
  if (name == "bracket") return ExposureMode::kBracket;
  if (name == "auto") return ExposureMode::kAuto;
  if (name == "fixed") return ExposureMode::kFixed;
  if (name == "sweep") return ExposureMode::kSweep;
  return std::nullopt;
}

std::string exposureModeName(ExposureMode mode) {
  switch (mode) {
    case ExposureMode::kBracket:
      return "bracket";
    case ExposureMode::kAuto:
      return "auto";
    case ExposureMode::kFixed:
      return "fixed";
    case ExposureMode::kSweep:
      return "sweep";
  }
  return "unknown";
}

std::string validate(const SchedulerConfig& c) {
  using common::outsideRange;
  for (const std::string& error : {outsideRange(ranges::kNExposures, c.n_exposures),
                                   outsideRange(ranges::kProbePeriod, c.probe_period_s),
                                   outsideRange(ranges::kProbeSettings, c.probe_settings),
                                   outsideRange(ranges::kSettleTime, c.settle_time_s),
                                   outsideRange(ranges::kThresholdFraction, c.threshold_fraction),
                                   outsideRange(ranges::kMinValidCount, c.min_valid_count),
                                   outsideRange(ranges::kSampleTimeout, c.sample_timeout_s),
                                   outsideRange(ranges::kFixedSetting, c.fixed_setting),
                                   outsideRange(ranges::kAutoTarget, c.auto_target),
                                   outsideRange(ranges::kSweepSettings, c.sweep_settings),
                                   outsideRange(ranges::kResponseDelay, c.response_delay_s),
                                   outsideRange(ranges::kReprobeDrop, c.reprobe_drop)}) {
    if (!error.empty()) return error;
  }
  return "";
}

ExposureScheduler::ExposureScheduler(const SchedulerConfig& config, double frame_period_s,
                                     double span_db)
    : config_(config),
      frame_period_s_(frame_period_s),
      span_db_(span_db),
      tolerance_s_(0.05 * frame_period_s),
      grey_world_(config.auto_target, span_db),
      pattern_(config.pattern, std::max(config.n_exposures, 1)) {
  const std::string error = validate(config);
  if (!error.empty()) throw std::invalid_argument("exposure scheduler: " + error);
  if (!(frame_period_s > 0.0)) throw std::invalid_argument("exposure scheduler: frame period");
}

void ExposureScheduler::configure(const SchedulerConfig& config) {
  const std::string error = validate(config);
  if (!error.empty()) throw std::invalid_argument("exposure scheduler: " + error);
  const SchedulerConfig old = config_;
  config_ = config;
  grey_world_ = GreyWorldController(config.auto_target, span_db_);
  pattern_ = CyclePattern(config.pattern, config.n_exposures);
  if (old.pattern != config.pattern || old.n_exposures != config.n_exposures) cycle_step_ = 0;
  const bool probe_changed =
      old.mode != config.mode || old.probe_settings != config.probe_settings ||
      old.sweep_settings != config.sweep_settings || old.settle_time_s != config.settle_time_s ||
      old.limits != config.limits || old.response_delay_known != config.response_delay_known ||
      old.response_delay_s != config.response_delay_s;
  // A probe cut short by new parameters runs again at once, not a period later.
  const bool probe_cut = probe_changed && (probe_.active || probe_.evaluating);
  if (probe_cut) probe_ = Probe{};
  if (old.limits != config.limits || old.n_exposures != config.n_exposures) {
    // Settings chosen for another mode or another nE: spaced between the limits until a probe.
    cycle_settings_.clear();
    pending_settings_.reset();
    exploration_ = pending_exploration_ = Exploration{};
    stale_settings_ = false;
    levels_.clear();
    ++generation_;
  }
  if (config.limits == LimitsMode::kFull) limits_ = ExposureLimits{};
  if (probe_cut || old.mode != config.mode || old.limits != config.limits ||
      (config.limits == LimitsMode::kAdaptive && old.n_exposures != config.n_exposures)) {
    next_probe_s_.reset();
  } else if (old.probe_period_s != config.probe_period_s && next_probe_s_) {
    *next_probe_s_ += config.probe_period_s - old.probe_period_s;
  }
}

void ExposureScheduler::command(double setting, FrameRole role, int cycle_index, double stamp_s,
                                FramePlan* plan, stereo::MergeTag merge, int setting_index) {
  commanded_ = setting;
  commanded_role_ = role;
  command_in_force_s_ = stamp_s + frame_period_s_;
  commands_.push_back(
      {stamp_s, setting, role, cycle_index, merge, probe_.id, generation_, setting_index});
  // Keep what the response delay can still reach, and a margin.
  while (commands_.size() > 2 &&
         commands_[1].issued_after_s + config_.response_delay_s + 4 * frame_period_s_ < stamp_s) {
    commands_.pop_front();
  }
  plan->command = setting;
}

const ExposureScheduler::Command* ExposureScheduler::effectiveAt(double stamp_s) const {
  for (auto it = commands_.rbegin(); it != commands_.rend(); ++it) {
    if (it->issued_after_s + config_.response_delay_s <= stamp_s + tolerance_s_) return &*it;
  }
  return nullptr;
}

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

void ExposureScheduler::commandCycle(double stamp_s, FramePlan* plan) {
  // New adaptive settings start with a set, so that no set mixes two choices.
  if (pending_settings_ && pattern_.position(cycle_step_) == 0) {
    cycle_settings_ = std::move(*pending_settings_);
    pending_settings_.reset();
    exploration_ = std::move(pending_exploration_);
    stale_settings_ = false;
    ++generation_;
    levels_.clear();
  }
  const uint64_t step = cycle_step_++;
  const int index = pattern_.index(step);
  const bool chosen = config_.limits == LimitsMode::kAdaptive && !stale_settings_ &&
                      static_cast<int>(cycle_settings_.size()) == config_.n_exposures;
  const int position = pattern_.position(step);
  if (chosen && (position == 0 || set_generation_ != generation_ ||
                 set_slots_.size() != cycle_settings_.size())) {
    planSet(position == 0);
  }
  // Settings known to have gone stale wait for the probe's choice on the full
  // range (the prior of a scene not yet seen), not on the settings that lost it.
  const double setting = chosen            ? set_slots_[index].setting
                         : stale_settings_ ? pattern_.setting(index, ExposureLimits{})
                                           : pattern_.setting(index, limits_);
  command(setting, FrameRole::kCycle, position, stamp_s, plan,
          stereo::MergeTag::set(position, config_.n_exposures),
          chosen ? set_slots_[index].chosen_index : index);
}

void ExposureScheduler::planSet(bool new_set) {
  if (set_generation_ != generation_) {
    set_generation_ = generation_;
    sets_of_choice_ = 0;
  }
  set_slots_.clear();
  for (size_t i = 0; i < cycle_settings_.size(); ++i) {
    set_slots_.push_back({cycle_settings_[i], static_cast<int>(i)});
  }
  // The exploring slot takes its own setting, then each explored one, a set each.
  const uint64_t turn = new_set ? sets_of_choice_++ % (exploration_.explored.size() + 1) : 0;
  if (turn > 0) set_slots_[exploration_.slot] = {exploration_.explored[turn - 1], -1};
  std::stable_sort(set_slots_.begin(), set_slots_.end(),
                   [](const SetSlot& a, const SetSlot& b) { return a.setting < b.setting; });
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
    // pixels' rate, lower than the scene's (doc/exposure.md).
    if (config_.response_delay_known) {
      settings.push_back(redraw_setting_ ? *redraw_setting_ : settings[settings.size() / 2]);
    }
    startProbe(settings);
    probe_.consecutive = config_.response_delay_known;
  }
  if (probe_.consecutive) {
    // One setting a frame; the response delay tells which frame shows which.
    const int index = static_cast<int>(probe_.next++);
    const int size = static_cast<int>(probe_.settings.size());
    command(probe_.settings[index], FrameRole::kProbe, 0, stamp_s, plan,
            stereo::MergeTag::set(index, size));
    if (index + 1 == size) {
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

void ExposureScheduler::onExposureNotTaken(double stamp_s, double shown_setting, FramePlan* plan) {
  // The command the frame should show: the last one issued a response delay
  // before it (not one issued after this frame, in this plan).
  const Command* expected = nullptr;
  for (auto it = commands_.rbegin(); it != commands_.rend() && !expected; ++it) {
    if (it->issued_after_s < stamp_s - tolerance_s_ &&
        it->issued_after_s + config_.response_delay_s <= stamp_s + tolerance_s_) {
      expected = &*it;
    }
  }
  FrameLabel& label = plan->frame;
  const int sample = label.sample_index;
  label.effective_setting = shown_setting;
  label.settled = false;
  label.sample_index = -1;
  label.merge = stereo::MergeTag::none();  // not the exposure its set or probe asked for
  if (expected && (!last_not_taken_s_ || *last_not_taken_s_ != expected->issued_after_s)) {
    ++commands_not_taken_;
    last_not_taken_s_ = expected->issued_after_s;
  }
  // A sample of the running probe (not of a sweep that has started over).
  const bool sampled = (probe_.active || probe_.evaluating) && sample >= 0 &&
                       sample < static_cast<int>(probe_.sample_stamps.size()) &&
                       probe_.sample_stamps[sample] &&
                       std::abs(*probe_.sample_stamps[sample] - stamp_s) <= tolerance_s_;
  if (sampled) {
    probe_.sample_stamps[sample].reset();
    if (probe_.consecutive) {
      onGap(stamp_s, 0);  // that setting's frame is lost
      return;
    }
    // The settling probe moved on: back to that setting, commanded again.
    probe_.next = static_cast<size_t>(sample);
    probe_.active = true;
    probe_.evaluating = false;
    const stereo::MergeTag merge =
        config_.limits == LimitsMode::kPaper ? stereo::MergeTag::none() : stereo::MergeTag::group();
    command(probe_.settings[probe_.next],
            commanded_role_ == FrameRole::kSweep ? FrameRole::kSweep : FrameRole::kProbe, 0,
            stamp_s, plan, merge);
    return;
  }
  // Sent again, unless a newer command (in this plan or still in flight) supersedes it.
  if (expected && !plan->command && expected == &commands_.back()) {
    command(expected->setting, expected->role, expected->cycle_index, stamp_s, plan,
            expected->merge, expected->setting_index);
  }
}

FramePlan ExposureScheduler::onFrame(double stamp_s, double mean_level) {
  const int missed = missedFrames(stamp_s);
  if (missed > 0) onGap(stamp_s, missed);
  FramePlan plan;
  FrameLabel& label = plan.frame;
  label.commanded_setting = commanded_;
  label.settled =
      commanded_ && stamp_s + tolerance_s_ >= command_in_force_s_ + config_.settle_time_s;
  label.n_exposures = config_.n_exposures;
  label.role = roleOf(config_.mode);
  const Command* effective = effectiveAt(stamp_s);
  if (effective) {
    label.role = effective->role;
    label.cycle_index = effective->cycle_index;
    label.effective_setting = effective->setting;
    label.merge = effective->merge;
    // A consecutive probe's frame is its sample at the setting it shows.
    const bool probe_frame = effective->role == FrameRole::kProbe &&
                             effective->merge.kind == stereo::MergeTag::Kind::kSet &&
                             (probe_.active || probe_.evaluating) && probe_.consecutive &&
                             effective->probe_id == probe_.id;
    const int index = effective->merge.index;
    if (probe_frame && index >= 0 && index < static_cast<int>(probe_.sample_stamps.size()) &&
        !probe_.sample_stamps[index]) {
      label.sample_index = index;
      probe_.sample_stamps[index] = stamp_s;
    }
    recent_frames_.push_back(
        {stamp_s, effective->role, effective->setting_index, effective->generation});
    if (recent_frames_.size() > kFrameMemory) recent_frames_.pop_front();
  }
  // Settled: long enough in force, and (by the response delay) what the frame shows.
  label.settled = label.settled && effective == &commands_.back();

  finishEvaluation(stamp_s, false);
  switch (config_.mode) {
    case ExposureMode::kBracket:
      if (config_.limits == LimitsMode::kFull) {
        limits_ = ExposureLimits{};
        commandCycle(stamp_s, &plan);
      } else if (config_.limits == LimitsMode::kAdaptive) {
        adaptiveFrame(stamp_s, &plan);
      } else if (probe_.active) {
        if (!advanceProbe(stamp_s, label.settled, &plan, FrameRole::kProbe)) {
          probe_.active = false;
          probe_.evaluating = true;
          probe_.finished_s = stamp_s;
          finishEvaluation(stamp_s, false);
          cycle_step_ = 0;
          commandCycle(stamp_s, &plan);
        }
      } else if (!probe_.evaluating &&
                 (!next_probe_s_ || stamp_s + tolerance_s_ >= *next_probe_s_)) {
        next_probe_s_ = stamp_s + config_.probe_period_s;
        startProbe(probeSettings(config_.probe_settings));
        advanceProbe(stamp_s, false, &plan, FrameRole::kProbe);
      } else {
        commandCycle(stamp_s, &plan);
      }
      break;
    case ExposureMode::kSweep:
      if (!probe_.active) startProbe(probeSettings(config_.sweep_settings));
      if (!advanceProbe(stamp_s, label.settled, &plan, FrameRole::kSweep)) {
        startProbe(probeSettings(config_.sweep_settings));
        advanceProbe(stamp_s, false, &plan, FrameRole::kSweep);
      }
      break;
    case ExposureMode::kFixed:
      if (!commanded_ || commanded_role_ != FrameRole::kFixed ||
          *commanded_ != config_.fixed_setting) {
        command(config_.fixed_setting, FrameRole::kFixed, 0, stamp_s, &plan);
      }
      break;
    case ExposureMode::kAuto:
      if (!commanded_ || commanded_role_ != FrameRole::kAuto) {
        command(config_.fixed_setting, FrameRole::kAuto, 0, stamp_s, &plan);
      } else if (label.settled) {
        command(grey_world_.next(*commanded_, mean_level), FrameRole::kAuto, 0, stamp_s, &plan);
      }
      break;
  }
  label.limits = limits_;
  return plan;
}

bool ExposureScheduler::onValidCount(double stamp_s, uint32_t valid_count) {
  return onValidity(stamp_s, valid_count, nullptr);
}

bool ExposureScheduler::onValidity(double stamp_s, uint32_t valid_count,
                                   const stereo::ValidMask* mask) {
  trackCycleCount(stamp_s, valid_count);
  if (!probe_.active && !probe_.evaluating) return false;
  for (size_t i = 0; i < probe_.sample_stamps.size(); ++i) {
    const auto& sample = probe_.sample_stamps[i];
    if (sample && !probe_.counts[i] && std::abs(*sample - stamp_s) <= tolerance_s_) {
      probe_.counts[i] = valid_count;
      if (mask && !mask->empty()) probe_.masks[i] = *mask;
      if (probe_.evaluating) finishEvaluation(stamp_s, false);
      return true;
    }
  }
  return false;
}

bool ExposureScheduler::awaitingValidCount() const {
  if (!probe_.active && !probe_.evaluating) return false;
  for (size_t i = 0; i < probe_.sample_stamps.size(); ++i) {
    if (probe_.sample_stamps[i] && !probe_.counts[i]) return true;
  }
  return false;
}

bool ExposureScheduler::awaitingValidCount(double stamp_s) const {
  if (!probe_.active && !probe_.evaluating) return false;
  for (size_t i = 0; i < probe_.sample_stamps.size(); ++i) {
    const auto& sample = probe_.sample_stamps[i];
    if (sample && !probe_.counts[i] && std::abs(*sample - stamp_s) <= tolerance_s_) return true;
  }
  return false;
}

std::optional<ProbeResult> ExposureScheduler::takeProbeResult() {
  std::optional<ProbeResult> result;
  result.swap(result_);
  return result;
}

}  // namespace hdr_stereo::exposure
