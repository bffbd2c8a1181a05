#include "irbnav/tools/error_stats.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace irbnav::tools {

double quantileSorted(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double rank = p * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (rank - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

ErrorStats errorStats(std::vector<double>& v) {
  ErrorStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean_m = sum / static_cast<double>(v.size());
  s.p67_m = quantileSorted(v, 0.67);
  s.p95_m = quantileSorted(v, 0.95);
  s.max_m = v.back();
  return s;
}

bool evaluate(const std::vector<ReferencePose>& reference, const std::vector<TrajectoryRow>& trajectory,
              hal::TimeUs after_us, EvalResult& out, std::string& error) {
  out = EvalResult{};
  std::vector<double> e, n, h;
  std::size_t hint = 0;
  for (const TrajectoryRow& r : trajectory) {
    if (!r.position_valid) {
      ++(r.status == "lost" ? out.rows_lost : out.rows_initialising);
      continue;
    }
    if (r.t_us < after_us) {
      ++out.rows_before_after;
      continue;
    }
    ReferencePose ref;
    if (!interpolateReference(reference, r.t_us, ref, &hint)) {
      ++out.rows_outside;
      continue;
    }
    const double de = r.p_n_m.x() - ref.p_n_m.x();
    const double dn = r.p_n_m.y() - ref.p_n_m.y();
    out.series.push_back({r.t_us, de, dn, r.fix_age_s});
    e.push_back(std::abs(de));
    n.push_back(std::abs(dn));
    h.push_back(std::hypot(de, dn));
    if (r.r95_m >= 0.0) {
      ++out.rows_with_radius;
      if (h.back() <= r.r95_m) ++out.rows_within_radius;
    }
  }
  out.rows_used = out.series.size();
  if (out.rows_used == 0) {
    error = fmt::format("no trajectory row to evaluate: {} initialising, {} lost, {} before --after, {} outside the "
                        "reference's span ({} rows in all)",
                        out.rows_initialising, out.rows_lost, out.rows_before_after, out.rows_outside,
                        trajectory.size());
    return false;
  }
  out.east = errorStats(e);
  out.north = errorStats(n);
  out.horizontal = errorStats(h);
  return true;
}

std::vector<FixAgeBin> errorByFixAge(const EvalResult& r, double width_s, std::size_t max_bins) {
  std::vector<std::vector<double>> errors;
  for (const ErrorSample& x : r.series) {
    if (!(x.fix_age_s >= 0.0)) continue;
    const double k = std::floor(x.fix_age_s / width_s);
    const std::size_t bin = k >= static_cast<double>(max_bins - 1) ? max_bins - 1 : static_cast<std::size_t>(k);
    if (errors.size() <= bin) errors.resize(bin + 1);
    errors[bin].push_back(std::hypot(x.e_m, x.n_m));
  }
  std::vector<FixAgeBin> out;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    if (errors[i].empty()) continue;
    FixAgeBin b;
    b.from_s = static_cast<double>(i) * width_s;
    b.to_s = i + 1 == max_bins ? HUGE_VAL : b.from_s + width_s;
    b.rows = errors[i].size();
    b.horizontal = errorStats(errors[i]);
    out.push_back(b);
  }
  return out;
}

}  // namespace irbnav::tools
