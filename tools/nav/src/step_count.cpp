#include "irbnav/tools/step_count.hpp"

#include <algorithm>
#include <cmath>

namespace irbnav::tools {

namespace {

/// [first, last] index ranges of the reference without dropouts.
std::vector<std::pair<std::size_t, std::size_t>> stretchesOf(const std::vector<ReferencePose>& ref) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (ref.size() < 3) return out;
  std::vector<hal::DurationUs> dt;
  for (std::size_t i = 1; i < ref.size(); ++i) dt.push_back(ref[i].t_us - ref[i - 1].t_us);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double max_dt = 1.5 * static_cast<double>(dt[dt.size() / 2]);
  std::size_t first = 0;
  for (std::size_t i = 1; i <= ref.size(); ++i) {
    if (i == ref.size() || static_cast<double>(ref[i].t_us - ref[i - 1].t_us) > max_dt) {
      out.emplace_back(first, i - 1);
      first = i;
    }
  }
  return out;
}

/// The vertical bounces of ref[a..b]: the detector on 9.80665 + ü.
std::vector<hal::TimeUs> referenceSteps(const std::vector<ReferencePose>& ref, std::size_t a, std::size_t b,
                                        const core::StepDetectorConfig& c) {
  core::StepWindow<double> win;
  std::vector<hal::TimeUs> steps;
  for (std::size_t i = a + 1; i < b; ++i) {
    const double h0 = hal::durationToSeconds(ref[i].t_us - ref[i - 1].t_us);
    const double h1 = hal::durationToSeconds(ref[i + 1].t_us - ref[i].t_us);
    const double vd = (ref[i + 1].p_n_m.z() - ref[i].p_n_m.z()) / h1 - (ref[i].p_n_m.z() - ref[i - 1].p_n_m.z()) / h0;
    const double accel_up = 2.0 * vd / (h0 + h1);
    const hal::DurationUs dt_us = i == a + 1 ? 0 : ref[i].t_us - ref[i - 1].t_us;
    if (core::updateSteps(win, 9.80665 + accel_up, ref[i].t_us, dt_us, c)) steps.push_back(win.last_step_t_us);
  }
  return steps;
}

std::size_t countIn(const std::vector<hal::TimeUs>& t, hal::TimeUs lo, hal::TimeUs hi) {
  return static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), hi) - std::lower_bound(t.begin(), t.end(), lo));
}

}  // namespace

std::vector<hal::TimeUs> detectSteps(const std::vector<hal::ImuSample>& samples, const core::StepDetectorConfig& c) {
  core::StepDetector<double> d(c);
  std::vector<hal::TimeUs> steps;
  for (const hal::ImuSample& s : samples) {
    if (d.update(s)) steps.push_back(d.lastStepUs());
  }
  return steps;
}

StepComparison compareSteps(const std::vector<hal::TimeUs>& imu_steps, const std::vector<ReferencePose>& ref,
                            const StepCountOptions& o) {
  StepComparison out;
  out.all_imu_steps = imu_steps.size();
  const hal::DurationUs settle_us = hal::secondsToDuration(o.settle_s);
  const hal::DurationUs match_us = hal::secondsToDuration(o.match_s);
  for (const auto& [a, b] : stretchesOf(ref)) {
    // A bounce in the stretch's last tail_s is not over when the stretch ends: the reference cannot confirm it.
    const hal::TimeUs lo = ref[a].t_us + settle_us, hi = ref[b].t_us - hal::secondsToDuration(o.tail_s);
    if (hal::durationToSeconds(ref[b].t_us - ref[a].t_us) < o.min_stretch_s) continue;
    const std::vector<hal::TimeUs> r = referenceSteps(ref, a, b, o.detector);
    ++out.stretches;
    out.compared_s += hal::durationToSeconds(hi - lo);
    out.reference_steps += countIn(r, lo, hi);
    const auto first = std::lower_bound(imu_steps.begin(), imu_steps.end(), lo);
    for (auto it = first; it != imu_steps.end() && *it <= hi; ++it) {
      ++out.imu_steps;
      const auto near = std::lower_bound(r.begin(), r.end(), *it - match_us);
      if (near != r.end() && *near <= *it + match_us) ++out.matched;
    }
  }
  if (out.compared_s > 0.0) {
    out.imu_cadence_hz = static_cast<double>(out.imu_steps) / out.compared_s;
    out.reference_cadence_hz = static_cast<double>(out.reference_steps) / out.compared_s;
  }
  return out;
}

SpeedFromSteps speedFromSteps(const std::vector<hal::ImuSample>& samples, const std::vector<ReferencePose>& ref,
                              const StepCountOptions& o) {
  std::vector<std::pair<double, double>> points;  // (reference speed, cadence)
  core::StepDetector<double> detector(o.detector);
  std::size_t next = 0;
  const hal::DurationUs half_us = 500'000;
  for (const auto& [a, b] : stretchesOf(ref)) {
    if (hal::durationToSeconds(ref[b].t_us - ref[a].t_us) < o.min_stretch_s) continue;
    std::size_t lo = a;
    for (hal::TimeUs t = ref[a].t_us + hal::secondsToDuration(o.settle_s); t + half_us <= ref[b].t_us; t += half_us) {
      while (lo < b && ref[lo].t_us < t - half_us) ++lo;
      std::size_t hi = lo;
      while (hi < b && ref[hi].t_us < t + half_us) ++hi;
      while (next < samples.size() && samples[next].t_meas_us <= t) detector.update(samples[next++]);
      const double dt_s = hal::durationToSeconds(ref[hi].t_us - ref[lo].t_us);
      if (dt_s < 0.9) continue;
      const double speed = (ref[hi].p_n_m - ref[lo].p_n_m).head<2>().norm() / dt_s;
      points.emplace_back(speed, detector.cadenceHz(t));
    }
  }
  SpeedFromSteps out;
  out.points = points.size();
  if (points.empty()) return out;
  std::vector<double> speeds;
  double sc = 0.0, cc = 0.0;
  for (const auto& [v, c] : points) {
    speeds.push_back(v);
    sc += v * c;
    cc += c * c;
  }
  std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
  out.median_speed_mps = speeds[speeds.size() / 2];
  out.step_length_m = cc > 0.0 ? sc / cc : 0.0;
  double e_const = 0.0, e_steps = 0.0;
  for (const auto& [v, c] : points) {
    e_const += (v - out.median_speed_mps) * (v - out.median_speed_mps);
    e_steps += (v - out.step_length_m * c) * (v - out.step_length_m * c);
  }
  out.rms_about_median_mps = std::sqrt(e_const / static_cast<double>(points.size()));
  out.rms_about_steps_mps = std::sqrt(e_steps / static_cast<double>(points.size()));
  return out;
}

}  // namespace irbnav::tools
