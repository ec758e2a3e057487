#include "hdr_stereo/exposure/exposure_scheduler.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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

// Frames remembered to place an N that arrives late.
constexpr size_t kFrameMemory = 256;

}  // namespace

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

void ExposureScheduler::onExposureNotTaken(double stamp_s, double shown_setting, FramePlan* plan) {
  relabel(stamp_s, shown_setting, true, plan);
}

void ExposureScheduler::onFrameInTransition(double stamp_s, double shown_setting, FramePlan* plan) {
  relabel(stamp_s, shown_setting, false, plan);
}

void ExposureScheduler::relabel(double stamp_s, double shown_setting, bool not_taken,
                                FramePlan* plan) {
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
  // Not the exposure its set or probe asked for: a set member's place is
  // lost (the set completes without it), anything else is not merged.
  label.merge = label.merge.kind == stereo::MergeTag::Kind::kSet
                    ? stereo::MergeTag::lost(label.merge.index, label.merge.size)
                    : stereo::MergeTag::none();
  if (not_taken && expected &&
      (!last_not_taken_s_ || *last_not_taken_s_ != expected->issued_after_s)) {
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
      // The frame showed another exposure (a command taken late, eyes or
      // features mid-transition): that setting is taken again after the
      // probe's others, once per setting at most; beyond, it is lost.
      if (probe_.retaken < static_cast<int>(probe_.settings.size())) {
        ++probe_.retaken;
        probe_.retakes.push_back(static_cast<size_t>(sample));
        probe_.active = true;
        probe_.evaluating = false;
        return;
      }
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
  if (not_taken && expected && !plan->command && expected == &commands_.back()) {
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
