#include "irbnav/tools/paper_tables.hpp"

#include <fmt/format.h>

#include <cmath>

#include "irbnav/tools/imu_denoise.hpp"

namespace irbnav::tools {

std::span<const TableCase> paperCases() {
  using core::BiasMode;
  using core::DriftMode;
  static constexpr TableCase kCases[] = {
      {"table-3", "without bias estimation, with wavelet denoising", ReplayMethod::kImu, BiasMode::kOff,
       DriftMode::kFixes, true},
      {"table-4", "drift from the fixes, bias estimated", ReplayMethod::kImu, BiasMode::kOn, DriftMode::kFixes, false},
      {"table-5", "drift from the device's attitude, bias estimated", ReplayMethod::kImu, BiasMode::kOn,
       DriftMode::kDevice, false},
      {"table-6", "without bias estimation or denoising", ReplayMethod::kImu, BiasMode::kOff, DriftMode::kFixes, false},
      {"table-7", "without drift estimation, bias estimated", ReplayMethod::kImu, BiasMode::kOn, DriftMode::kOff,
       false},
      {"eskf", "the error-state filter: every fix weighed by its sigma (beyond the paper)", ReplayMethod::kEskf,
       BiasMode::kOn, DriftMode::kFixes, false},
      {"eskf-ped", "the error-state filter with pedestrian constraints (level walking, walking speed)",
       ReplayMethod::kEskfPed, BiasMode::kOn, DriftMode::kFixes, false},
      {"hold", "baseline: hold the last fix (no IMU)", ReplayMethod::kHold, BiasMode::kOff, DriftMode::kOff, false},
      {"constant-velocity", "baseline: constant velocity from the last two fixes (no IMU)",
       ReplayMethod::kConstantVelocity, BiasMode::kOff, DriftMode::kOff, false},
  };
  return kCases;
}

const TableCase* findTableCase(const std::string& id) {
  for (const TableCase& c : paperCases()) {
    if (id == c.id) return &c;
  }
  return nullptr;
}

namespace {

hal::TimeUs measuredFrom(hal::TimeUs reference_start_us, const TableSpec& spec, const FixPlan& plan) {
  const double after_fixes_s =
      spec.after_fixes > 0 ? plan.first_s + (spec.after_fixes - 1) * plan.interval_s + plan.latency_s : 0.0;
  return reference_start_us + hal::secondsToDuration(std::fmax(spec.after_s, after_fixes_s));
}

}  // namespace

bool runTables(const TableSpec& spec, TableResult& out, const std::function<void(int, int)>& progress,
               std::string& error) {
  std::vector<TableCase> cases;
  for (const std::string& id : spec.case_ids) {
    const TableCase* c = findTableCase(id);
    if (c == nullptr) {
      std::string known;
      for (const TableCase& k : paperCases()) known += std::string(known.empty() ? "" : ", ") + k.id;
      error = fmt::format("unknown method '{}' (expected one of: {})", id, known);
      return false;
    }
    cases.push_back(*c);
  }
  if (cases.empty()) cases.assign(paperCases().begin(), paperCases().end());
  std::vector<ReferencePose> truth;
  if (!readReference(spec.truth_path, truth, error)) return false;
  std::unique_ptr<ImuInput> in = openImuInput(spec.input, error);
  if (!in) return false;
  out = TableResult{};
  out.cases = cases;
  out.input_format = in->formatName();
  std::vector<InputEvent> events;
  std::size_t attitudes = 0;
  hal::TimeUs first = hal::kTimeUnknownUs, last = hal::kTimeUnknownUs;
  InputEvent e;
  while (in->next(e)) {
    if (e.kind == InputEvent::Kind::kAttitude) {
      ++attitudes;
    } else {
      ++out.samples;
      if (first == hal::kTimeUnknownUs) first = e.imu.t_meas_us;
      last = e.imu.t_meas_us;
    }
    events.push_back(e);
  }
  if (!in->error().empty()) {
    error = in->error();
    return false;
  }
  if (out.samples < 2) {
    error = fmt::format("{}: fewer than two IMU samples", fmt::join(spec.input.files, " "));
    return false;
  }
  out.span_s = hal::durationToSeconds(last - first);
  // table-3's input: the recording denoised as the paper did (db4, level 7, offline; imu_denoise.hpp).
  std::vector<InputEvent> denoised = events;
  std::string denoise_error;
  if (!denoiseEvents(denoised, spec.denoise, denoise_error)) denoised.clear();
  const int total = static_cast<int>(cases.size() * spec.intervals_s.size());
  int done = 0;
  out.cells.assign(cases.size(), std::vector<TableCell>(spec.intervals_s.size()));
  for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) {
    FixPlan plan = spec.fixes;
    plan.interval_s = spec.intervals_s[j];
    const std::vector<hal::AbsoluteFix> fixes = generateFixes(truth, plan);
    for (std::size_t c = 0; c < cases.size(); ++c) {
      TableCell& cell = out.cells[c][j];
      const TableCase& tc = cases[c];
      if (tc.needs_denoise && denoised.empty()) {
        cell.why_not = denoise_error;
      } else if (tc.drift == core::DriftMode::kDevice && tc.method == ReplayMethod::kImu && attitudes == 0) {
        cell.why_not = "needs the device's attitude (a GX3-35 capture); this input has none";
      } else {
        ReplayConfig cfg;
        cfg.method = tc.method;
        cfg.nav.bias = tc.bias;
        cfg.nav.drift = tc.drift;
        cfg.filter = spec.filter;
        cfg.use_float = spec.use_float;
        ReplayRunner runner(cfg, fixes);
        MemoryImuInput mem(denoised.empty() || !tc.needs_denoise ? events : denoised);
        std::vector<TrajectoryRow> rows;
        rows.reserve(out.samples);
        std::string err;
        replayInput(mem, runner, nullptr, &rows, nullptr, err);
        cell.summary = runner.summary();
        if (evaluate(truth, rows, measuredFrom(truth.front().t_us, spec, plan), cell.eval, err)) {
          cell.ran = true;
        } else {
          cell.why_not = err;
        }
      }
      if (progress) progress(++done, total);
    }
  }
  return true;
}

std::string tablesMarkdown(const TableSpec& spec, const TableResult& r) {
  std::string s;
  const std::vector<TableCase>& cases = r.cases;
  s += fmt::format("Input: {} ({}), {} samples over {:.1f} s; reference {}.\n", fmt::join(spec.input.files, " "),
                   r.input_format, r.samples, r.span_s, spec.truth_path);
  s += fmt::format("Fixes: latency {} s (jitter ±{} s), noise {} m / {:.2f}° per axis, {}; measured after {} s{}.\n\n",
                   spec.fixes.latency_s, spec.fixes.jitter_s, spec.fixes.sigma_pos_m,
                   spec.fixes.sigma_att_rad * 180.0 / 3.14159265358979323846,
                   spec.fixes.attitude ? "with attitude" : "position only", spec.after_s,
                   spec.after_fixes > 0 ? fmt::format(" and after the arrival of fix {}", spec.after_fixes) : "");
  // Side by side: the 2D 67 % error of every case at every interval.
  s += "| method | what |";
  for (double iv : spec.intervals_s) s += fmt::format(" {} s, 2D 67 % |", iv);
  s += "\n|---|---|";
  for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) s += "---:|";
  s += "\n";
  for (std::size_t c = 0; c < cases.size(); ++c) {
    s += fmt::format("| {} | {} |", cases[c].id, cases[c].title);
    for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) {
      const TableCell& cell = r.cells[c][j];
      s += cell.ran ? fmt::format(" {:.3f} |", cell.eval.horizontal.p67_m) : std::string(" – |");
    }
    s += "\n";
  }
  s += "\n";
  for (std::size_t c = 0; c < cases.size(); ++c) {
    s += fmt::format("### {}: {}\n\n| error |", cases[c].id, cases[c].title);
    for (double iv : spec.intervals_s) s += fmt::format(" {0} s mean | {0} s 67 % | {0} s 95 % |", iv);
    s += "\n|---|";
    for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) s += "---:|---:|---:|";
    s += "\n";
    bool any_missing = false;
    for (int axis = 0; axis < 3; ++axis) {
      s += fmt::format("| {} |", axis == 0 ? "E" : (axis == 1 ? "N" : "2D"));
      for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) {
        const TableCell& cell = r.cells[c][j];
        if (!cell.ran) {
          s += " – | – | – |";
          any_missing = true;
          continue;
        }
        const ErrorStats& e = axis == 0 ? cell.eval.east : (axis == 1 ? cell.eval.north : cell.eval.horizontal);
        s += fmt::format(" {:.3f} | {:.3f} | {:.3f} |", e.mean_m, e.p67_m, e.p95_m);
      }
      s += "\n";
    }
    if (any_missing) {
      for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) {
        if (!r.cells[c][j].ran) {
          s += fmt::format("\nNot run ({} s): {}.\n", spec.intervals_s[j], r.cells[c][j].why_not);
          break;
        }
      }
    }
    s += "\n";
  }
  s += "Errors in metres: mean, 67th and 95th percentile of |E|, |N| and the 2D error over every output row "
       "(the real-time estimate at each IMU sample).\n";
  return s;
}

std::string tablesCsv(const TableSpec& spec, const TableResult& r) {
  std::string s = "case,interval_s,error,mean_m,p67_m,p95_m,rows,within_r95,status\n";
  const std::vector<TableCase>& cases = r.cases;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    for (std::size_t j = 0; j < spec.intervals_s.size(); ++j) {
      const TableCell& cell = r.cells[c][j];
      for (int axis = 0; axis < 3; ++axis) {
        const char* name = axis == 0 ? "E" : (axis == 1 ? "N" : "2D");
        if (!cell.ran) {
          s += fmt::format("{},{},{},,,,0,,\"not run: {}\"\n", cases[c].id, spec.intervals_s[j], name, cell.why_not);
          continue;
        }
        const ErrorStats& e = axis == 0 ? cell.eval.east : (axis == 1 ? cell.eval.north : cell.eval.horizontal);
        const double within = axis == 2 ? cell.eval.withinRadius() : -1.0;
        s += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{},{},ok\n", cases[c].id, spec.intervals_s[j], name, e.mean_m,
                         e.p67_m, e.p95_m, cell.eval.rows_used, within < 0.0 ? std::string() : fmt::format("{:.4f}", within));
      }
    }
  }
  return s;
}

}  // namespace irbnav::tools
