// `irbnav table`: the paper's Tables 3-7 and the two baselines in one run (tools/nav/paper_tables.hpp).
#include <cmath>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "stream_lag_options.hpp"
#include "filter_options.hpp"
#include "fix_options.hpp"
#include "progress.hpp"
#include "irbnav/tools/paper_tables.hpp"

namespace irbnav::tools {

namespace {

struct TableOptions {
  TableSpec spec;
  FixNoiseOptions noise;
  std::string markdown, csv;
  std::string scalar = "double";
  FilterOptions filter;
};

int run(TableOptions o) {
  std::string noise_err;
  if (!applyFixNoiseOptions(o.noise, o.spec.fixes, noise_err)) {
    fmt::print(stderr, "irbnav table: {}\n", noise_err);
    return 1;
  }
  o.spec.use_float = o.scalar == "float";
  o.spec.filter = filterConfig(o.filter);
  TableResult r;
  std::string err;
  Progress bar("table");
  if (!runTables(o.spec, r, [&](int d, int t) { bar.update(static_cast<std::uint64_t>(d), static_cast<std::uint64_t>(t)); },
                 err)) {
    bar.done();
    fmt::print(stderr, "irbnav table: {}\n", err);
    return 1;
  }
  bar.done();
  const std::string md = tablesMarkdown(o.spec, r);
  fmt::print(reportStream({o.markdown, o.csv}), "{}", md);
  if ((!o.markdown.empty() && !writeTextFile(o.markdown, md, err)) ||
      (!o.csv.empty() && !writeTextFile(o.csv, tablesCsv(o.spec, r), err))) {
    fmt::print(stderr, "irbnav table: {}\n", err);
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addTableCommand(CLI::App& app) {
  auto o = std::make_shared<TableOptions>();
  o->spec.fixes.latency_s = 2.0;
  CLI::App* cmd = app.add_subcommand("table", "The paper's Tables 3-7 and two no-IMU baselines, in one run");
  cmd->add_option("--imu", o->spec.input.files, "The IMU recording")->required()->expected(1, 2);
  cmd->add_option("--format", o->spec.input.format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  addStreamLagOptions(cmd, o->spec.input);
  cmd->add_option("--truth", o->spec.truth_path, "Reference trajectory CSV (fixes are sampled from it)")->required();
  cmd->add_option("--methods", o->spec.case_ids,
                  "Cases to run, in order (default all): table-3 ... table-7, eskf, eskf-ped, hold, constant-velocity")
      ->delimiter(',');
  addFilterOptions(cmd, o->filter);
  cmd->add_option("--intervals", o->spec.intervals_s, "Fix intervals, s")
      ->delimiter(',')
      ->check(finiteRange(0.01, 3600.0))
      ->capture_default_str();
  addFixNoiseOptions(cmd, o->spec.fixes, o->noise, false);
  cmd->add_option("--seed", o->spec.fixes.seed, "Seed of the fixes' noise")->capture_default_str();
  cmd->add_option("--after", o->spec.after_s, "Do not measure the first S seconds")
      ->check(finiteRange(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--after-fixes", o->spec.after_fixes,
                  "Do not measure before the N-th fix has arrived (per interval: its capture time plus the latency)")
      ->check(finiteRange(0, 1000))
      ->capture_default_str();
  cmd->add_option("--scalar", o->scalar, "The core's scalar")
      ->check(CLI::IsMember({"double", "float"}))
      ->capture_default_str();
  cmd->add_flag("--increments", o->spec.input.prefer_increments, "GX3-35: integrate delta theta / delta velocity");
  cmd->add_option("--markdown", o->markdown, "Also write the Markdown tables to a file");
  cmd->add_option("--csv", o->csv, "Write the figures as CSV (case,interval_s,error,mean_m,p67_m,p95_m,rows,within_r95,status)");
  cmd->footer("Exit codes: 0 done; 1 unreadable input or a write failure; 2 bad usage.\n"
              "table-3 denoises the whole recording first (db4, level 7, offline as the paper did). A configuration\n"
              "this input cannot run is listed with the reason (table-5 needs a GX3-35 capture with the device's\n"
              "attitude).");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
