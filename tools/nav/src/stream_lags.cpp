#include "irbnav/tools/stream_lags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace irbnav::tools {
namespace {

struct Series {
  std::vector<hal::TimeUs> t_us;
  std::vector<double> v;
};

enum class Stream : std::uint8_t { kAccel, kGyro };

/// The IMU's vectors averaged with the reference stencil's own weighting (a triangle of half-width
/// `half_us` for the second difference, a box for the rotation over the window), then their norms. Both
/// kernels are symmetric: the smoothing adds no delay.
Series imuSeries(const std::vector<hal::ImuSample>& imu, Stream which, hal::DurationUs half_us) {
  Series s;
  s.t_us.reserve(imu.size());
  s.v.reserve(imu.size());
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    const hal::TimeUs t = imu[i].t_meas_us;
    while (lo < imu.size() && imu[lo].t_meas_us <= t - half_us) ++lo;
    while (hi < imu.size() && imu[hi].t_meas_us < t + half_us) ++hi;
    double sum[3] = {0, 0, 0}, wsum = 0.0;
    for (std::size_t j = lo; j < hi; ++j) {
      const double d = std::fabs(static_cast<double>(imu[j].t_meas_us - t)) / static_cast<double>(half_us);
      const double w = which == Stream::kAccel ? 1.0 - d : 1.0;
      const auto& x = which == Stream::kAccel ? imu[j].f_b_mps2 : imu[j].omega_b_radps;
      for (int c = 0; c < 3; ++c) sum[c] += w * x[static_cast<std::size_t>(c)];
      wsum += w;
    }
    if (wsum <= 0.0) continue;
    s.t_us.push_back(t);
    s.v.push_back(std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / wsum);
  }
  return s;
}

/// The reference's rotation rate and specific-force norm at every frame whose ±m stencil is evenly spaced.
void referenceSeries(const std::vector<ReferencePose>& ref, const StreamLagOptions& o, Series& accel, Series& gyro) {
  const auto m = static_cast<std::size_t>(std::max(1, o.stencil_frames));
  for (std::size_t k = m; k + m < ref.size(); ++k) {
    const double h_us = static_cast<double>(ref[k + m].t_us - ref[k - m].t_us) / static_cast<double>(2 * m);
    if (h_us <= 0.0) continue;
    bool even = true;
    for (std::size_t j = k - m; j < k + m && even; ++j) {
      even = std::fabs(static_cast<double>(ref[j + 1].t_us - ref[j].t_us) - h_us) < 0.25 * h_us;
    }
    if (!even) continue;
    const double span_s = static_cast<double>(m) * h_us * 1e-6;
    const Eigen::Vector3d a_n = (ref[k + m].p_n_m - 2.0 * ref[k].p_n_m + ref[k - m].p_n_m) / (span_s * span_s);
    const Eigen::Vector3d f_n = a_n + Eigen::Vector3d(0.0, 0.0, o.gravity_mps2);  // ENU: g_n = (0, 0, −g)
    const Eigen::Quaterniond dq = ref[k - m].q_nb.conjugate() * ref[k + m].q_nb;
    const double angle_rad = 2.0 * std::atan2(dq.vec().norm(), std::fabs(dq.w()));
    accel.t_us.push_back(ref[k].t_us);
    accel.v.push_back(f_n.norm());
    gyro.t_us.push_back(ref[k].t_us);
    gyro.v.push_back(angle_rad / (2.0 * span_s));
  }
}

struct Correlation {
  double r = -2.0;
  std::size_t n = 0;
};

/// Pearson's r of ref(t_k) against imu(t_k + lag), linear interpolation, over the frames the IMU covers.
Correlation correlate(const Series& ref, const Series& imu, hal::DurationUs lag_us) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  std::size_t n = 0, j = 0;
  for (std::size_t k = 0; k < ref.t_us.size(); ++k) {
    const hal::TimeUs t = ref.t_us[k] + lag_us;
    while (j + 1 < imu.t_us.size() && imu.t_us[j + 1] < t) ++j;
    if (j + 1 >= imu.t_us.size() || imu.t_us[j] > t) continue;
    const auto span = static_cast<double>(imu.t_us[j + 1] - imu.t_us[j]);
    if (span <= 0.0 || span > 100'000.0) continue;  // no interpolation across a gap in the IMU
    const double u = static_cast<double>(t - imu.t_us[j]) / span;
    const double y = imu.v[j] + u * (imu.v[j + 1] - imu.v[j]);
    const double x = ref.v[k];
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
    ++n;
  }
  Correlation c;
  c.n = n;
  if (n < 3) return c;
  const double nn = static_cast<double>(n);
  const double cov = sxy - sx * sy / nn, vx = sxx - sx * sx / nn, vy = syy - sy * sy / nn;
  if (!(vx > 0.0) || !(vy > 0.0)) return c;
  c.r = cov / std::sqrt(vx * vy);
  return c;
}

LagEstimate search(const Series& ref, const Series& imu, const StreamLagOptions& o) {
  LagEstimate e;
  const hal::DurationUs step = std::max<hal::DurationUs>(1, o.step_us);
  const auto steps = static_cast<long>(o.max_lag_us / step);
  std::vector<Correlation> rs;
  rs.reserve(static_cast<std::size_t>(2 * steps + 1));
  std::size_t best = 0;
  for (long i = -steps; i <= steps; ++i) {
    rs.push_back(correlate(ref, imu, i * step));
    if (rs.back().r > rs[best].r) best = rs.size() - 1;
  }
  e.r_at_zero = rs[static_cast<std::size_t>(steps)].r;
  e.r = rs[best].r;
  e.frames = rs[best].n;
  if (e.frames < o.min_frames) {
    e.why = fmt::format("only {} reference frames overlap the IMU (at least {} needed)", e.frames, o.min_frames);
    return e;
  }
  if (best == 0 || best + 1 == rs.size()) {
    e.why = fmt::format("the best correlation (r {:.2f}) lies at the edge of the ±{} ms search", e.r,
                        o.max_lag_us / 1000);
    return e;
  }
  if (e.r < o.min_r) {
    e.why = fmt::format("the best correlation, r {:.2f}, is below {:.2f}: no lag can be trusted", e.r, o.min_r);
    return e;
  }
  const double rm = rs[best - 1].r, r0 = rs[best].r, rp = rs[best + 1].r;
  const double den = rm - 2.0 * r0 + rp;
  const double frac = den < 0.0 ? std::clamp(0.5 * (rm - rp) / den, -0.5, 0.5) : 0.0;
  e.lag_us = (static_cast<long>(best) - steps) * step + std::lround(frac * static_cast<double>(step));
  e.ok = true;
  return e;
}

}  // namespace

StreamLags estimateStreamLags(const std::vector<hal::ImuSample>& imu, const std::vector<ReferencePose>& ref,
                              const StreamLagOptions& options) {
  Series ref_accel, ref_gyro;
  referenceSeries(ref, options, ref_accel, ref_gyro);
  hal::DurationUs half_us = 0;
  if (ref.size() > 1) {
    // The stencil's half-width at the reference's typical spacing.
    std::vector<hal::DurationUs> steps;
    for (std::size_t k = 1; k < ref.size(); ++k) steps.push_back(ref[k].t_us - ref[k - 1].t_us);
    std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
    half_us = steps[steps.size() / 2] * std::max(1, options.stencil_frames);
  }
  StreamLags out;
  if (half_us <= 0) {
    out.accel.why = out.gyro.why = "the reference has fewer than two frames";
    return out;
  }
  out.accel = search(ref_accel, imuSeries(imu, Stream::kAccel, half_us), options);
  out.gyro = search(ref_gyro, imuSeries(imu, Stream::kGyro, half_us), options);
  if (!imu.empty()) {
    // Too little overlap usually means two clocks: say where each lies.
    const std::string spans = fmt::format("; the IMU spans {:.3f} to {:.3f} s and the reference {:.3f} to {:.3f} "
                                          "s: are they on one clock?",
                                          hal::durationToSeconds(imu.front().t_meas_us),
                                          hal::durationToSeconds(imu.back().t_meas_us),
                                          hal::durationToSeconds(ref.front().t_us), hal::durationToSeconds(ref.back().t_us));
    for (LagEstimate* e : {&out.accel, &out.gyro}) {
      if (!e->ok && e->frames < options.min_frames) e->why += spans;
    }
  }
  return out;
}

std::string describeLag(const LagEstimate& e) {
  if (!e.ok) return "not estimated: " + e.why;
  return fmt::format("{:.1f} ms (r {:.3f}; {:.3f} with none; {} frames)", static_cast<double>(e.lag_us) / 1000.0,
                     e.r, e.r_at_zero, e.frames);
}

}  // namespace irbnav::tools
