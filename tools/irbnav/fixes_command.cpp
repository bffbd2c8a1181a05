// `irbnav fixes`: IRB-like fixes sampled from a reference trajectory (tools/nav/fix_generator.hpp).
#include <cmath>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "fix_options.hpp"
#include "irbnav/tools/fix_generator.hpp"

namespace irbnav::tools {

namespace {

struct FixesOptions {
  std::string truth, out;
  FixPlan plan;
  FixNoiseOptions noise;
};

int run(FixesOptions o) {
  std::string err;
  std::vector<ReferencePose> ref;
  if (!readReference(o.truth, ref, err)) {
    fmt::print(stderr, "irbnav fixes: {}\n", err);
    return 1;
  }
  std::string noise_err;
  if (!applyFixNoiseOptions(o.noise, o.plan, noise_err)) {
    fmt::print(stderr, "irbnav fixes: {}\n", noise_err);
    return 1;
  }
  const std::vector<hal::AbsoluteFix> fixes = generateFixes(ref, o.plan);
  if (fixes.empty()) {
    fmt::print(stderr, "irbnav fixes: {}: the reference ({:.3f} s) is shorter than the first fix's offset\n", o.truth,
               hal::durationToSeconds(ref.back().t_us - ref.front().t_us));
    return 1;
  }
  std::string comment = fmt::format(
      "irbnav {} fixes from {}: every {} s from +{} s, latency {} s, jitter ±{} s, sigma {} m / {} deg, {}, seed {}",
      IRBNAV_VERSION, o.truth, o.plan.interval_s, o.plan.first_s, o.plan.latency_s, o.plan.jitter_s,
      o.plan.sigma_pos_m, o.noise.sigma_att_deg, o.plan.attitude ? "with attitude" : "position only", o.plan.seed);
  if (o.plan.outlier_fraction > 0.0) {
    // The file says what it holds: outliers claim the usual sigma, so nothing else would tell.
    comment += fmt::format(", outliers {} ({} m, {} deg)", o.plan.outlier_fraction, o.plan.outlier_pos_m,
                           o.plan.outlier_att_deg);
  }
  if (o.plan.stated_scale != 1.0) comment += fmt::format(", stated sigma {} x the noise's", o.plan.stated_scale);
  if (!writeFixes(o.out, fixes, comment, err)) {
    fmt::print(stderr, "irbnav fixes: {}\n", err);
    return 1;
  }
  if (o.out != "-") {
    fmt::print("irbnav fixes: {} fixes over {:.3f} s written to {}\n", fixes.size(),
               hal::durationToSeconds(fixes.back().t_meas_us - fixes.front().t_meas_us), o.out);
  }
  return 0;
}

}  // namespace

CommandAction addFixesCommand(CLI::App& app) {
  auto o = std::make_shared<FixesOptions>();
  CLI::App* cmd = app.add_subcommand("fixes", "Sample IRB-like fixes (late, noisy) from a reference trajectory");
  cmd->add_option("--truth", o->truth, "Reference trajectory CSV (t_s,e_m,n_m,u_m,qw,qx,qy,qz)")->required();
  cmd->add_option("--interval", o->plan.interval_s, "Seconds between captures")
      ->required()
      ->check(finiteRange(0.01, 3600.0));
  addFixNoiseOptions(cmd, o->plan, o->noise, true);
  cmd->add_option("--first", o->plan.first_s, "Offset of the first capture from the reference's start, s")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--seed", o->plan.seed, "Random seed (the same seed gives the same fixes)")->capture_default_str();
  cmd->add_option("--out", o->out, "Fixes CSV to write (- for standard output)")->required();
  cmd->footer("Exit codes: 0 written; 1 unreadable reference or write failure; 2 bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
