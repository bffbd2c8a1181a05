#include "irbnav/tools/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

namespace irbnav::tools {

namespace {

struct Box {
  double x0, y0, w, h;  // pixels
  double min_x, max_x, min_y, max_y;  // data
  double px(double x) const { return x0 + (x - min_x) / (max_x - min_x) * w; }
  double py(double y) const { return y0 + h - (y - min_y) / (max_y - min_y) * h; }
};

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void pad() {
    if (!(hi > lo)) {
      lo -= 1.0;
      hi += 1.0;
    }
    const double m = 0.05 * (hi - lo);
    lo -= m;
    hi += m;
  }
};

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

// Every k-th point so a polyline stays under ~4,000 points.
template <typename T, typename F>
std::string polyline(const std::vector<T>& v, F&& xy, const char* colour, double width) {
  std::string pts;
  const std::size_t k = std::max<std::size_t>(1, v.size() / 4000);
  for (std::size_t i = 0; i < v.size(); i += k) {
    double x = 0, y = 0;
    if (!xy(v[i], x, y)) continue;
    pts += fmt::format("{:.1f},{:.1f} ", x, y);
  }
  return fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" points=\"{}\"/>\n", colour, width, pts);
}

std::string axes(const Box& b, const char* xlabel, const char* ylabel) {
  std::string s = fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n",
                              b.x0, b.y0, b.w, b.h);
  const AxisTicks tx = niceTicks(b.min_x, b.max_x), ty = niceTicks(b.min_y, b.max_y);
  for (const double fx : tx.values) {
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#444\"/>\n", b.px(fx),
                     b.y0 + b.h, b.y0 + b.h + 4);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\">{:.{}f}</text>\n",
                     b.px(fx), b.y0 + b.h + 16, fx, tx.decimals);
  }
  for (const double fy : ty.values) {
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#444\"/>\n", b.x0 - 4,
                     b.py(fy), b.x0);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">{:.{}f}</text>\n",
                     b.x0 - 6, b.py(fy) + 4, fy, ty.decimals);
  }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\">{}</text>\n",
                   b.x0 + b.w / 2, b.y0 + b.h + 30, xlabel);
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 "
                   "{:.1f} {:.1f})\">{}</text>\n",
                   b.x0 - 44, b.y0 + b.h / 2, b.x0 - 44, b.y0 + b.h / 2, ylabel);
  return s;
}

}  // namespace

AxisTicks niceTicks(double lo, double hi, int max_ticks) {
  AxisTicks t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || max_ticks < 2) return t;
  // The step of 10^k below (hi - lo) / (max_ticks - 1) gives too many ticks or just enough; 10^(k+1) above
  // it never too many: the search ends by then.
  const int k = static_cast<int>(std::floor(std::log10((hi - lo) / (max_ticks - 1))));
  for (int e = k; e <= k + 1; ++e) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double step = m * std::pow(10.0, e);
      const double first = std::ceil(lo / step), last = std::floor(hi / step);
      if (last - first + 1.0 > max_ticks && e <= k) continue;
      t.step = step;
      t.decimals = e < 0 ? -e : 0;
      for (double i = first; i <= last; i += 1.0) t.values.push_back(i == 0.0 ? 0.0 : i * step);  // never "-0"
      return t;
    }
  }
  return t;
}

std::string plotTitle(std::string_view trajectory_path, std::string_view reference_path) {
  const std::filesystem::path ref(reference_path), traj(trajectory_path);
  std::string walk = ref.stem().string();
  if ((walk == "truth" || walk == "reference") && ref.has_parent_path()) {
    const std::string folder = ref.parent_path().filename().string();
    if (!folder.empty() && folder != "." && folder != "..") walk = folder;
  }
  return fmt::format("{}: {} against the reference", walk, traj.filename().string());
}

std::string renderSvg(const PlotData& d) {
  const double width = 1100, height = 520;
  std::string s = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
                              "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                              width, height);
  s += fmt::format("<text x=\"20\" y=\"24\" font-size=\"15\">{}</text>\n", escape(d.title));
  // Plan view, equal scales.
  Range e, n;
  for (const ReferencePose& p : *d.reference) {
    e.add(p.p_n_m.x());
    n.add(p.p_n_m.y());
  }
  for (const TrajectoryRow& r : *d.trajectory) {
    if (!r.position_valid) continue;
    e.add(r.p_n_m.x());
    n.add(r.p_n_m.y());
  }
  e.pad();
  n.pad();
  const double side = 420;
  const double span = std::max(e.hi - e.lo, n.hi - n.lo);
  const double ce = (e.lo + e.hi) / 2, cn = (n.lo + n.hi) / 2;
  const Box plan{70, 50, side, side, ce - span / 2, ce + span / 2, cn - span / 2, cn + span / 2};
  s += axes(plan, "East [m]", "North [m]");
  s += polyline(*d.reference, [&](const ReferencePose& p, double& x, double& y) {
    x = plan.px(p.p_n_m.x());
    y = plan.py(p.p_n_m.y());
    return true;
  }, "#2a7", 2.0);
  s += polyline(*d.trajectory, [&](const TrajectoryRow& r, double& x, double& y) {
    if (!r.position_valid) return false;
    x = plan.px(r.p_n_m.x());
    y = plan.py(r.p_n_m.y());
    return true;
  }, "#c33", 1.0);
  if (d.fixes != nullptr) {
    for (const hal::AbsoluteFix& f : *d.fixes) {
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"#36c\"/>\n", plan.px(f.p_n_m[0]),
                       plan.py(f.p_n_m[1]));
    }
  }
  s += "<text x=\"80\" y=\"66\" font-size=\"12\" fill=\"#2a7\">reference</text>\n"
       "<text x=\"160\" y=\"66\" font-size=\"12\" fill=\"#c33\">trajectory</text>\n"
       "<text x=\"240\" y=\"66\" font-size=\"12\" fill=\"#36c\">fixes</text>\n";
  // Error over time.
  const std::vector<ErrorSample>& series = d.eval->series;
  Range t, err;
  err.add(0.0);
  for (const ErrorSample& x : series) {
    t.add(hal::durationToSeconds(x.t_us));
    err.add(std::hypot(x.e_m, x.n_m));
  }
  t.pad();
  err.hi *= 1.05;
  const Box eb{600, 50, 470, side, t.lo, t.hi, 0.0, err.hi > 0 ? err.hi : 1.0};
  s += axes(eb, "time [s]", "2D error [m]");
  if (d.fixes != nullptr) {
    for (const hal::AbsoluteFix& f : *d.fixes) {
      const double ft = hal::durationToSeconds(f.t_meas_us);
      if (ft < eb.min_x || ft > eb.max_x) continue;
      s += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#36c\" "
                       "stroke-opacity=\"0.3\"/>\n",
                       eb.px(ft), eb.y0, eb.px(ft), eb.y0 + eb.h);
    }
  }
  s += polyline(series, [&](const ErrorSample& x, double& px, double& py) {
    px = eb.px(hal::durationToSeconds(x.t_us));
    py = eb.py(std::hypot(x.e_m, x.n_m));
    return true;
  }, "#c33", 1.0);
  s += fmt::format("<text x=\"610\" y=\"66\" font-size=\"12\">2D: mean {:.3f} m, 67 % {:.3f} m, 95 % {:.3f} m "
                   "(blue lines: fix captures)</text>\n",
                   d.eval->horizontal.mean_m, d.eval->horizontal.p67_m, d.eval->horizontal.p95_m);
  s += "</svg>\n";
  return s;
}

}  // namespace irbnav::tools
