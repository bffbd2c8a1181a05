// `irbnav eval`: a trajectory against its reference, the paper's way (tools/nav/error_stats.hpp): mean, 67 %
// and 95 % of the absolute East and North errors and of the 2D error. Text, JSON, and an SVG figure.
#include <cmath>
#include <memory>
#include <string>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "finite_range.hpp"
#include "trajectory_format_option.hpp"
#include "commands.hpp"
#include "irbnav/tools/svg_plot.hpp"
#include "irbnav/tools/tum_trajectory.hpp"

namespace irbnav::tools {

namespace {

struct EvalOptions {
  std::string truth, traj, plot, fixes, title;
  std::string truth_format = "auto", traj_format = "auto";
  double after_s = 0.0;
  double by_fix_age_s = 0.0;
  bool json = false;
};

nlohmann::json statsJson(const ErrorStats& s) {
  return {{"mean_m", s.mean_m}, {"p67_m", s.p67_m}, {"p95_m", s.p95_m}, {"max_m", s.max_m}};
}

constexpr std::size_t kMaxFixAgeBins = 20;

nlohmann::json fixAgeJson(const std::vector<FixAgeBin>& bins) {
  nlohmann::json j = nlohmann::json::array();
  for (const FixAgeBin& b : bins) {
    j.push_back({{"from_s", b.from_s},
                 {"to_s", std::isinf(b.to_s) ? nlohmann::json(nullptr) : nlohmann::json(b.to_s)},
                 {"rows", b.rows},
                 {"horizontal", statsJson(b.horizontal)}});
  }
  return j;
}

void printFixAge(std::FILE* report, const std::vector<FixAgeBin>& bins) {
  if (bins.empty()) {
    fmt::print(report, "2D error by fix age: no used row has a fix age (a TUM trajectory carries none)\n");
    return;
  }
  fmt::print(report, "2D error by fix age (the time since the capture of the newest fix in use):\n");
  fmt::print(report, "{:<13} {:>7} {:>9} {:>9} {:>9} {:>9}\n", "fix age [s]", "rows", "mean [m]", "67 % [m]",
             "95 % [m]", "max [m]");
  for (const FixAgeBin& b : bins) {
    const std::string span =
        std::isinf(b.to_s) ? fmt::format(">= {:g}", b.from_s) : fmt::format("{:g} - {:g}", b.from_s, b.to_s);
    fmt::print(report, "{:<13} {:>7} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}\n", span, b.rows, b.horizontal.mean_m,
               b.horizontal.p67_m, b.horizontal.p95_m, b.horizontal.max_m);
  }
}

int run(const EvalOptions& o) {
  std::string err;
  std::vector<ReferencePose> ref;
  std::vector<TrajectoryRow> traj;
  std::vector<hal::AbsoluteFix> fixes;
  TrajectoryFormat truth_format = TrajectoryFormat::kIrbnav, traj_format = TrajectoryFormat::kIrbnav;
  trajectoryFormatFromName(o.truth_format, o.truth, truth_format);  // the options' checks admit the names only
  trajectoryFormatFromName(o.traj_format, o.traj, traj_format);
  if (!readReferenceAs(truth_format, o.truth, ref, err) || !readTrajectoryAs(traj_format, o.traj, traj, err) ||
      (!o.fixes.empty() && !readFixes(o.fixes, fixes, err))) {
    fmt::print(stderr, "irbnav eval: {}\n", err);
    return 1;
  }
  EvalResult r;
  if (!evaluate(ref, traj, ref.front().t_us + hal::secondsToDuration(o.after_s), r, err)) {
    fmt::print(stderr, "irbnav eval: {}: {}\n", o.traj, err);
    return 1;
  }
  std::FILE* report = reportStream({o.plot});  // with the plot on standard output, the figures go aside
  const std::vector<FixAgeBin> by_age =
      o.by_fix_age_s > 0.0 ? errorByFixAge(r, o.by_fix_age_s, kMaxFixAgeBins) : std::vector<FixAgeBin>{};
  if (o.json) {
    nlohmann::json j = {{"truth", o.truth},
                              {"trajectory", o.traj},
                              {"after_s", o.after_s},
                              {"rows_used", r.rows_used},
                              {"rows_initialising", r.rows_initialising},
                              {"rows_lost", r.rows_lost},
                              {"rows_before_after", r.rows_before_after},
                              {"rows_outside_reference", r.rows_outside},
                              {"east", statsJson(r.east)},
                              {"north", statsJson(r.north)},
                              {"horizontal", statsJson(r.horizontal)},
                              {"rows_with_r95", r.rows_with_radius},
                              {"within_r95", r.rows_with_radius == 0 ? nlohmann::json(nullptr)
                                                                     : nlohmann::json(r.withinRadius())}};
    if (o.by_fix_age_s > 0.0) j["by_fix_age"] = fixAgeJson(by_age);
    fmt::print(report, "{}\n", j.dump(2));
  } else {
    fmt::print(report, "irbnav eval: {} against {} (after {} s)\n", o.traj, o.truth, o.after_s);
    fmt::print(report, "rows: {} used; not used: {} initialising, {} lost, {} before --after, {} outside the reference\n",
               r.rows_used, r.rows_initialising, r.rows_lost, r.rows_before_after, r.rows_outside);
    fmt::print(report, "{:<6} {:>9} {:>9} {:>9} {:>9}\n", "error", "mean [m]", "67 % [m]", "95 % [m]", "max [m]");
    for (const auto& [name, s] : {std::pair<const char*, const ErrorStats&>{"E", r.east}, {"N", r.north},
                                  {"2D", r.horizontal}}) {
      fmt::print(report, "{:<6} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}\n", name, s.mean_m, s.p67_m, s.p95_m, s.max_m);
    }
    if (r.rows_with_radius > 0) {
      fmt::print(report, "2D error within the 95 % radius (r95_m): {:.1f} % of {} rows\n", 100.0 * r.withinRadius(),
                 r.rows_with_radius);
    }
    if (o.by_fix_age_s > 0.0) printFixAge(report, by_age);
  }
  if (!o.plot.empty()) {
    PlotData d{o.title.empty() ? plotTitle(o.traj, o.truth) : o.title, &ref, &traj, o.fixes.empty() ? nullptr : &fixes,
               &r};
    if (!writeTextFile(o.plot, renderSvg(d), err)) {
      fmt::print(stderr, "irbnav eval: {}\n", err);
      return 1;
    }
    if (!o.json) fmt::print(report, "plot: {}\n", o.plot);
  }
  return 0;
}

}  // namespace

CommandAction addEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "Measure a trajectory against a reference (mean, 67 %, 95 % of |E|, |N|, 2D)");
  cmd->add_option("--truth", o->truth, "Reference trajectory (irbnav's CSV or TUM)")->required();
  cmd->add_option("--traj", o->traj, "Trajectory written by irbnav replay, or any tool's in the TUM form")->required();
  addTrajectoryFormatOption(cmd, "--truth-format", o->truth_format,
                            "The reference's form: irbnav (t_s,e_m,n_m,u_m,qw,qx,qy,qz), tum (t x y z qx qy qz qw), "
                            "auto (tum when the name ends in .tum)");
  addTrajectoryFormatOption(cmd, "--traj-format", o->traj_format,
                            "The trajectory's form: irbnav, tum, auto (as --truth-format)");
  cmd->add_option("--after", o->after_s, "Ignore rows in the first S seconds of the reference")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--by-fix-age", o->by_fix_age_s,
                  "Also the 2D error by the rows' fix age, in bins of S seconds (the last of 20 bins holds the "
                  "rest): how the error grows between fixes (0: not shown)")
      ->check(finiteRange(0.0, 3600.0))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the figures as JSON");
  cmd->add_option("--plot", o->plot, "Write an SVG: both trajectories, the fixes and the error over time");
  cmd->add_option("--fixes", o->fixes, "Fixes CSV to mark on the plot");
  cmd->add_option("--title", o->title,
                  "The plot's title (default: the walk, named by the reference's file or, for a file named truth or "
                  "reference, its folder; then the trajectory's file)");
  cmd->footer("Exit codes: 0 measured; 1 unreadable input or no row to measure; 2 bad usage.\n"
              "Percentiles are of the absolute errors, linear between order statistics (numpy's default).");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
