#include "irbnav/tools/replay_runner.hpp"

#include <algorithm>

#include "irbnav/core/attitude_history.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/sample_history.hpp"

namespace irbnav::tools {

const char* replayMethodName(ReplayMethod m) {
  switch (m) {
    case ReplayMethod::kImu: return "dabove";
    case ReplayMethod::kEskf: return "eskf";
    case ReplayMethod::kEskfPed: return "eskf-ped";
    case ReplayMethod::kHold: return "hold";
    case ReplayMethod::kConstantVelocity: return "constant-velocity";
  }
  return "unknown";
}

bool replayMethodFromName(const std::string& name, ReplayMethod& out) {
  if (name == "imu") {  // the name before the filter existed
    out = ReplayMethod::kImu;
    return true;
  }
  for (ReplayMethod m : {ReplayMethod::kImu, ReplayMethod::kEskf, ReplayMethod::kEskfPed, ReplayMethod::kHold,
                         ReplayMethod::kConstantVelocity}) {
    if (name == replayMethodName(m)) {
      out = m;
      return true;
    }
  }
  return false;
}

struct ReplayRunner::Engine {
  virtual ~Engine() = default;
  virtual void onImu(const hal::ImuSample& s, TrajectoryRow& row) = 0;
  virtual void onAttitude(const hal::AttitudeSample& /*a*/) {}
  virtual void fill(ReplaySummary& sum) const = 0;
};

namespace {

template <typename S>
void fillRow(const core::NavOutput<S>& o, hal::TimeUs t_us, TrajectoryRow& row) {
  row.t_us = t_us;
  row.position_valid = o.position_valid;
  row.p_n_m = o.state.p_n_m.template cast<double>();
  row.v_n_mps = o.state.v_n_mps.template cast<double>();
  row.q_nb = o.state.q_nb.template cast<double>();
  row.fix_age_s = o.fix_age_us < 0 ? -1.0 : hal::durationToSeconds(o.fix_age_us);
  row.r95_m = o.position_valid ? static_cast<double>(o.r95_m) : -1.0;
  row.status = core::navStatusName(o.status);
}

// The last guard of the output (the estimators' integrity checks make it unreachable): a valid row with a
// non-finite value is published as lost, and counted.
void guardRow(TrajectoryRow& row, std::uint64_t& not_finite) {
  if (!row.position_valid || trajectoryRowIsFinite(row)) return;
  row.position_valid = false;
  row.status = "lost";
  ++not_finite;
}

// Completed rewind-and-replay jobs, seen from outside: one ends when the navigator stops being busy after
// a fix was accepted or while it was busy.
struct JobCounter {
  std::uint64_t completed = 0;
  bool was_busy = false;
  template <typename Nav>
  void afterStep(const Nav& nav, std::uint32_t applied_before) {
    if ((nav.diagnostics().fixes_applied != applied_before || was_busy) && !nav.busy()) ++completed;
    was_busy = nav.busy();
  }
};

// The counters both navigators keep under the same names.
template <typename Diagnostics>
void fillCommon(const Diagnostics& d, ReplaySummary& sum) {
  sum.applied = d.fixes_applied;
  sum.nav_too_old = d.fixes_too_old;
  sum.nav_duplicate = d.fixes_duplicate;
  sum.replay_steps_total = d.replay_steps_total;
  sum.replay_steps_max = d.replay_steps_max;
  sum.refixes_max = d.refixes_max;
  sum.jobs_split = d.jobs_split;
  sum.imu_rejected = d.imu_rejected;
  sum.imu_gaps = d.imu_gaps;
  sum.integrity = d.integrity;
}

template <typename S>
struct NavEngine final : ReplayRunner::Engine {
  core::SampleHistory<S, kHistorySamples> samples;
  core::FixHistory<S, kHistoryFixes> fixes;
  core::AttitudeHistory<S, kHistorySamples> attitudes;
  core::Navigator<S> nav;
  core::NavLoop<S> loop;
  JobCounter jobs;

  NavEngine(const ReplayConfig& c, core::FixQueueBase& q)
      : nav(c.nav, samples, fixes, &attitudes), loop(nav, q, c.loop) {}

  void onImu(const hal::ImuSample& s, TrajectoryRow& row) override {
    nav.onImu(s);
    const std::uint32_t applied_before = nav.diagnostics().fixes_applied;
    loop.step(s.t_meas_us);
    jobs.afterStep(nav, applied_before);
    fillRow(nav.output(), s.t_meas_us, row);
  }
  void onAttitude(const hal::AttitudeSample& a) override { nav.onDeviceAttitude(a); }
  void fill(ReplaySummary& sum) const override {
    const core::NavigatorDiagnostics& d = nav.diagnostics();
    fillCommon(d, sum);
    sum.device_attitudes = d.device_attitudes;
    sum.device_attitude_missing = d.device_attitude_missing;
    sum.jobs = jobs.completed;
    sum.loop_overruns = loop.diagnostics().overruns;
    sum.ill_conditioned = d.ill_conditioned;
    sum.windows_truncated = d.windows_truncated;
  }
};

// The error-state filter in the same loop.
template <typename S>
struct FilterEngine final : ReplayRunner::Engine {
  core::SampleHistory<S, kHistorySamples> samples;
  core::FixHistory<S, kHistoryFixes> fixes;
  core::CheckpointHistory<S, kHistoryCheckpoints> checkpoints;
  core::FilterNavigator<S> nav;
  core::NavLoop<S, core::FilterNavigator<S>> loop;

  JobCounter jobs;
  bool modes_on = false;
  std::array<std::uint64_t, 4> carrying{};

  FilterEngine(const ReplayConfig& c, core::FixQueueBase& q)
      : nav(withPedestrian(c), samples, fixes, checkpoints),
        loop(nav, q, c.loop),
        modes_on(c.method == ReplayMethod::kEskfPed && core::modesOn(c.filter.filter.pedestrian)) {}

  static core::FilterNavigatorConfig withPedestrian(const ReplayConfig& c) {
    core::FilterNavigatorConfig f = c.filter;
    if (c.method == ReplayMethod::kEskfPed) {
      f.filter.pedestrian.level_walking = true;
      f.filter.pedestrian.walking_speed = true;
      bool mode_standstill = false;  // a carrying mode may detect standstill where the base does not
      for (const core::ModeConstraints& m : f.filter.pedestrian.by_mode) mode_standstill |= m.standstill_accel_std_mps2 > 0.0f;
      f.filter.pedestrian.standstill = f.filter.pedestrian.standstill_accel_std_mps2 > 0.0 || mode_standstill;
      f.filter.pedestrian.walking_direction = f.filter.pedestrian.direction_sigma_mps > 0.0;
    }
    return f;
  }

  void onImu(const hal::ImuSample& s, TrajectoryRow& row) override {
    nav.onImu(s);
    const std::uint32_t applied_before = nav.diagnostics().fixes_applied;
    loop.step(s.t_meas_us);
    jobs.afterStep(nav, applied_before);
    if (modes_on) ++carrying[static_cast<std::size_t>(nav.filter().carryingMode())];
    fillRow(nav.output(), s.t_meas_us, row);
  }
  void fill(ReplaySummary& sum) const override {
    const core::FilterNavigatorDiagnostics& d = nav.diagnostics();
    sum.carrying_samples = carrying;
    fillCommon(d, sum);
    sum.loop_overruns = loop.diagnostics().overruns;
    sum.position_gated = d.position_gated;
    sum.attitude_gated = d.attitude_gated;
    sum.fixes_waiting = d.fixes_waiting;
    sum.forced = d.forced;
    sum.checkpoints = d.checkpoints_written;
    sum.filter_restarts = d.filter_restarts;
    sum.pedestrian_paused = nav.filter().pedestrianPaused();
    sum.jobs = jobs.completed;
  }
};

// The baselines: no IMU, the validated fixes only (docs/accuracy.md).
struct BaselineEngine final : ReplayRunner::Engine {
  ReplayMethod method;
  core::FixQueueBase& queue;
  std::vector<hal::AbsoluteFix> arrived;  // by capture time
  std::uint32_t applied = 0, duplicate = 0;

  BaselineEngine(ReplayMethod m, core::FixQueueBase& q) : method(m), queue(q) {}

  void onImu(const hal::ImuSample& s, TrajectoryRow& row) override {
    hal::AbsoluteFix f;
    while (queue.pop(f)) {
      const auto at = std::lower_bound(arrived.begin(), arrived.end(), f.t_meas_us,
                                       [](const hal::AbsoluteFix& a, hal::TimeUs t) { return a.t_meas_us < t; });
      if (at != arrived.end() && at->t_meas_us == f.t_meas_us) {
        ++duplicate;
        continue;
      }
      arrived.insert(at, f);
      ++applied;
    }
    row.t_us = s.t_meas_us;
    row.status = replayMethodName(method);
    const std::size_t need = method == ReplayMethod::kHold ? 1 : 2;
    if (arrived.size() < need) {
      row.position_valid = false;
      row.fix_age_s = arrived.empty() ? -1.0 : hal::durationToSeconds(s.t_meas_us - arrived.back().t_meas_us);
      row.status = "initialising";
      return;
    }
    const hal::AbsoluteFix& b = arrived.back();
    const Eigen::Vector3d pb(b.p_n_m[0], b.p_n_m[1], b.p_n_m[2]);
    row.position_valid = true;
    row.fix_age_s = hal::durationToSeconds(s.t_meas_us - b.t_meas_us);
    row.q_nb = Eigen::Quaterniond(b.q_nb[0], b.q_nb[1], b.q_nb[2], b.q_nb[3]);
    if (method == ReplayMethod::kHold) {
      row.p_n_m = pb;
      row.v_n_mps.setZero();
      return;
    }
    const hal::AbsoluteFix& a = arrived[arrived.size() - 2];
    const Eigen::Vector3d pa(a.p_n_m[0], a.p_n_m[1], a.p_n_m[2]);
    row.v_n_mps = (pb - pa) / hal::durationToSeconds(b.t_meas_us - a.t_meas_us);
    row.p_n_m = pb + row.v_n_mps * row.fix_age_s;
  }
  void fill(ReplaySummary& sum) const override {
    sum.applied = applied;
    sum.nav_duplicate = duplicate;
  }
};

}  // namespace

ReplayRunner::ReplayRunner(const ReplayConfig& config, std::vector<hal::AbsoluteFix> fixes)
    : config_(config), by_arrival_(std::move(fixes)), queue_(std::make_unique<core::FixQueue<64>>()) {
  std::stable_sort(by_arrival_.begin(), by_arrival_.end(), [](const hal::AbsoluteFix& a, const hal::AbsoluteFix& b) {
    return a.t_rx_us != b.t_rx_us ? a.t_rx_us < b.t_rx_us : a.t_meas_us < b.t_meas_us;
  });
  queue_->setHorizon(config.horizon_us);
  queue_->setLimits(config.fix_limits);
  sum_.fixes_in_file = by_arrival_.size();
  if (config.method == ReplayMethod::kEskf || config.method == ReplayMethod::kEskfPed) {
    if (config.use_float) {
      engine_ = std::make_unique<FilterEngine<float>>(config, *queue_);
    } else {
      engine_ = std::make_unique<FilterEngine<double>>(config, *queue_);
    }
  } else if (config.method != ReplayMethod::kImu) {
    engine_ = std::make_unique<BaselineEngine>(config.method, *queue_);
  } else if (config.use_float) {
    engine_ = std::make_unique<NavEngine<float>>(config, *queue_);
  } else {
    engine_ = std::make_unique<NavEngine<double>>(config, *queue_);
  }
}

ReplayRunner::~ReplayRunner() = default;

bool ReplayRunner::onImu(const hal::ImuSample& sample, TrajectoryRow& row) {
  // A sample without a usable time (unknown, beyond ±2^52 µs, or not after the previous one) has no place
  // in a trajectory whose times increase: skipped and counted, no row.
  if (!hal::isPlausibleTime(sample.t_meas_us) ||
      (sum_.t_last_us != hal::kTimeUnknownUs && sample.t_meas_us <= sum_.t_last_us)) {
    ++sum_.samples_untimed;
    return false;
  }
  ++sum_.samples;
  if (sum_.t_first_us == hal::kTimeUnknownUs) sum_.t_first_us = sample.t_meas_us;
  sum_.t_last_us = sample.t_meas_us;
  while (next_fix_ < by_arrival_.size() && by_arrival_[next_fix_].t_rx_us <= sample.t_meas_us) {
    queue_->push(by_arrival_[next_fix_++]);  // the verdict is counted by the queue
    ++sum_.fixes_delivered;
  }
  engine_->onImu(sample, row);
  guardRow(row, sum_.rows_not_finite);
  return true;
}

bool ReplayRunner::addFix(const hal::AbsoluteFix& fix) {
  if (sum_.t_last_us != hal::kTimeUnknownUs && fix.t_rx_us <= sum_.t_last_us) return false;
  if (!by_arrival_.empty() && fix.t_rx_us <= by_arrival_.back().t_rx_us) return false;
  by_arrival_.push_back(fix);
  ++sum_.fixes_in_file;
  return true;
}

void ReplayRunner::onDeviceAttitude(const hal::AttitudeSample& attitude) { engine_->onAttitude(attitude); }

ReplaySummary ReplayRunner::summary() const {
  ReplaySummary s = sum_;
  engine_->fill(s);
  for (std::size_t v = 0; v < s.queue_verdicts.size(); ++v) {
    s.queue_verdicts[v] = queue_->count(static_cast<core::FixVerdict>(v));
  }
  s.fixes_never_arrived = by_arrival_.size() - next_fix_;
  s.still_queued = static_cast<std::uint32_t>(queue_->size());
  return s;
}

}  // namespace irbnav::tools

namespace irbnav::tools {

bool replayInput(ImuInput& input, ReplayRunner& runner, TextWriter* out, std::vector<TrajectoryRow>* rows,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress, std::string& error,
                 TrajectoryFormat format) {
  InputEvent e;
  TrajectoryRow row;
  std::uint64_t n = 0;
  while (input.next(e)) {
    if (e.kind == InputEvent::Kind::kAttitude) {
      runner.onDeviceAttitude(e.attitude);
      continue;
    }
    if (!runner.onImu(e.imu, row)) continue;
    if (out != nullptr && out->isOpen()) {
      if (format == TrajectoryFormat::kIrbnav) {
        out->line(formatTrajectoryRow(row));
      } else if (const std::string tum = formatTumRow(row); !tum.empty()) {
        out->line(tum);
      }
      if (out->failed()) {  // a full disk or a closed pipe: no point replaying the rest
        error = out->failure();
        return false;
      }
    }
    if (rows != nullptr) rows->push_back(row);
    if (progress && (++n & 4095u) == 0) progress(input.bytesDone(), input.bytesTotal());
  }
  if (progress) progress(input.bytesTotal(), input.bytesTotal());
  if (!input.error().empty()) {
    error = input.error();
    return false;
  }
  return true;
}

}  // namespace irbnav::tools

#include <fmt/format.h>

namespace irbnav::tools {

std::vector<std::string> summaryLines(const ReplaySummary& s, double wall_s) {
  std::vector<std::string> out;
  const double span_s = s.samples > 1 ? hal::durationToSeconds(s.t_last_us - s.t_first_us) : 0.0;
  out.push_back(fmt::format("samples: {} over {:.3f} s ({} rejected, {} gaps); device attitudes: {}{}", s.samples,
                            span_s, s.imu_rejected, s.imu_gaps, s.device_attitudes,
                            s.samples_untimed != 0 ? fmt::format("; {} skipped without a usable time (unknown, or "
                                                                 "not after the previous sample)", s.samples_untimed)
                                                   : std::string()));
  std::string rejected;
  std::uint32_t n_rejected = 0;
  for (std::size_t v = 1; v < s.queue_verdicts.size(); ++v) {
    if (s.queue_verdicts[v] == 0) continue;
    n_rejected += s.queue_verdicts[v];
    rejected += fmt::format(", {} {}", s.queue_verdicts[v], core::fixVerdictName(static_cast<core::FixVerdict>(v)));
  }
  if (s.nav_too_old != 0) rejected += fmt::format(", {} older than the IMU history", s.nav_too_old);
  if (s.nav_duplicate != 0) rejected += fmt::format(", {} duplicate capture times", s.nav_duplicate);
  n_rejected += s.nav_too_old + s.nav_duplicate;
  out.push_back(fmt::format("fixes: {} in the file, {} applied, {} rejected{}; {} arrive after the last sample{}",
                            s.fixes_in_file, s.applied, n_rejected, rejected, s.fixes_never_arrived,
                            s.still_queued != 0 ? fmt::format(", {} still queued at the end", s.still_queued)
                                                : std::string()));
  if (s.jobs != 0 || s.replay_steps_total != 0) {
    out.push_back(fmt::format("replays: {} completed, {} strapdown steps in all, worst {} steps ({} fixes re-derived "
                              "at most), {} split over loop steps, {} loop overruns",
                              s.jobs, s.replay_steps_total, s.replay_steps_max, s.refixes_max, s.jobs_split,
                              s.loop_overruns));
  }
  if (s.ill_conditioned != 0 || s.windows_truncated != 0 || s.device_attitude_missing != 0) {
    out.push_back(fmt::format("estimation: {} ill-conditioned bias solves (bias kept), {} windows truncated by the "
                              "history, {} drift solves without a device attitude",
                              s.ill_conditioned, s.windows_truncated, s.device_attitude_missing));
  }
  if (s.checkpoints != 0 || s.position_gated != 0 || s.attitude_gated != 0 || s.fixes_waiting != 0) {
    out.push_back(fmt::format("filter: {} positions and {} attitudes rejected by the innovation gate, {} fixes fused "
                              "past it after its lock-out, {} fixes before the first attitude (unused), {} "
                              "checkpoints written",
                              s.position_gated, s.attitude_gated, s.forced, s.fixes_waiting, s.checkpoints));
  }
  if (s.pedestrian_paused != 0) {
    out.push_back(fmt::format("pedestrian constraints: {} updates paused while the phone rotated faster than "
                              "--ped-max-gyro-rms (a phone swinging in the hand)",
                              s.pedestrian_paused));
  }
  const std::uint64_t mode_rows = s.carrying_samples[0] + s.carrying_samples[1] + s.carrying_samples[2] +
                                  s.carrying_samples[3];
  if (mode_rows != 0) {
    const auto share = [&](core::CarryingMode m) {
      return 100.0 * static_cast<double>(s.carrying_samples[static_cast<std::size_t>(m)]) / static_cast<double>(mode_rows);
    };
    out.push_back(fmt::format("carrying mode detected (the constraints by mode): steady {:.1f} %, at the ear {:.1f} "
                              "%, swinging {:.1f} %, unknown {:.1f} % of {} samples",
                              share(core::CarryingMode::kSteady), share(core::CarryingMode::kAtEar),
                              share(core::CarryingMode::kSwinging), share(core::CarryingMode::kUnknown), mode_rows));
  }
  if (s.rows_not_finite != 0) {
    out.push_back(fmt::format("warning: {} rows held a non-finite estimate the integrity checks missed: written as "
                              "lost", s.rows_not_finite));
  }
  if (s.integrity.losses != 0) {
    std::string why;
    for (std::size_t f = 1; f < s.integrity.faults.size(); ++f) {
      if (s.integrity.faults[f] == 0) continue;
      why += fmt::format("{}{} {}", why.empty() ? "" : ", ", s.integrity.faults[f],
                         core::integrityFaultName(static_cast<core::IntegrityFault>(f)));
    }
    out.push_back(fmt::format("warning: the estimate was lost {} times ({}): no position until the next fix after "
                              "each; {} fixes captured before a loss refused",
                              s.integrity.losses, why, s.integrity.fixes_before_reset));
  }
  if (s.filter_restarts != 0) {
    out.push_back(fmt::format("warning: the filter started over {} times: a late fix found no checkpoint before it "
                              "within the sample history (the history is too short for the latency)",
                              s.filter_restarts));
  }
  if (wall_s > 0.0) {
    out.push_back(fmt::format("wall time {:.3f} s, {:.0f} samples/s, real-time factor {:.0f}", wall_s,
                              static_cast<double>(s.samples) / wall_s, span_s / wall_s));
  }
  return out;
}

}  // namespace irbnav::tools
