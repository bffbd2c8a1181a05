// The replay of a recording with late fixes: the simulator's files through both input paths, fixes that
// become visible at their arrival time, the baselines, the float core, the paper's tables.
#include "irbnav/tools/replay_runner.hpp"

#include <cmath>
#include <memory>

#include "irbnav/tools/fix_generator.hpp"
#include "irbnav/tools/paper_tables.hpp"
#include "irbnav/tools/simulated_imu_source.hpp"
#include "irbnav/tools/walk_simulator.hpp"
#include "tools_test_util.hpp"

#include "CppUTest/TestHarness.h"

using namespace irbnav;

namespace {

// The walk of every test: 30 s of a simulated GX3-35, fixes every second arriving 2 s late. Written afresh
// by each test's setup (a few tens of ms), so nothing outlives a test (CppUTest's leak check).
std::unique_ptr<tools::SimResult> g_walk;

const tools::SimResult& walk() { return *g_walk; }

void makeWalk() {
  tools::SimSpec spec;
  spec.duration_s = 30.0;
  spec.out_dir = irbnav::test::scratchDir() + "/walk";
  spec.fixes.interval_s = 1.0;
  spec.fixes.latency_s = 2.0;
  std::string err;
  g_walk = std::make_unique<tools::SimResult>();
  CHECK_TRUE_TEXT(tools::simulateWalk(spec, *g_walk, err), err.c_str());
}

std::vector<tools::TrajectoryRow> replay(const std::string& imu, const std::string& format,
                                         const tools::ReplayConfig& cfg, tools::ReplaySummary* summary = nullptr,
                                         const std::vector<hal::AbsoluteFix>* fixes_in = nullptr) {
  std::vector<hal::AbsoluteFix> fixes;
  std::string err;
  if (fixes_in != nullptr) {
    fixes = *fixes_in;
  } else {
    CHECK_TRUE_TEXT(tools::readFixes(walk().fixes_csv, fixes, err), err.c_str());
  }
  auto in = tools::openImuInput(tools::InputOptions{{imu}, format, false}, err);
  CHECK_TEXT(in != nullptr, err.c_str());
  tools::ReplayRunner runner(cfg, fixes);
  std::vector<tools::TrajectoryRow> rows;
  CHECK_TRUE_TEXT(tools::replayInput(*in, runner, nullptr, &rows, nullptr, err), err.c_str());
  if (summary != nullptr) *summary = runner.summary();
  return rows;
}

tools::EvalResult measure(const std::vector<tools::TrajectoryRow>& rows) {
  std::vector<tools::ReferencePose> truth;
  std::string err;
  CHECK_TRUE(tools::readReference(walk().truth_csv, truth, err));
  tools::EvalResult ev;
  CHECK_TRUE_TEXT(tools::evaluate(truth, rows, 0, ev, err), err.c_str());
  return ev;
}

}  // namespace

TEST_GROUP(ReplayRunner) {
  void setup() override { makeWalk(); }
  void teardown() override { g_walk.reset(); }
};

TEST(ReplayRunner, TheSimulatorsCaptureAndCsvGiveTheSameTrajectory) {
  tools::ReplaySummary s_mip, s_csv;
  const auto mip = replay(walk().imu_bin, "auto", tools::ReplayConfig{}, &s_mip);
  const auto csv = replay(walk().imu_csv, "auto", tools::ReplayConfig{}, &s_csv);
  LONGS_EQUAL(3001, walk().samples);
  LONGS_EQUAL(walk().samples, s_mip.samples);
  LONGS_EQUAL(walk().samples, s_csv.samples);
  LONGS_EQUAL(walk().samples, s_mip.device_attitudes);  // the capture carries the device's attitude
  LONGS_EQUAL(0, s_csv.device_attitudes);
  LONGS_EQUAL(31, s_mip.fixes_in_file);
  LONGS_EQUAL(29, s_mip.applied);            // the last two arrive after the last sample
  LONGS_EQUAL(2, s_mip.fixes_never_arrived);
  double worst = 0.0;
  for (std::size_t k = 0; k < mip.size(); ++k) {
    LONGS_EQUAL(csv[k].t_us, mip[k].t_us);  // the device clock maps to the same times (16 µs ticks, 100 Hz)
    CHECK_EQUAL(csv[k].position_valid, mip[k].position_valid);
    if (mip[k].position_valid) worst = std::max(worst, (mip[k].p_n_m - csv[k].p_n_m).norm());
  }
  CHECK(worst < 5e-3);  // float32 on the wire against the CSV's 9 digits
  const tools::EvalResult ev = measure(mip);
  CHECK(ev.horizontal.mean_m < 0.1);  // a GX3-35 with exact fixes every second (docs/accuracy.md)
}

TEST(ReplayRunner, AFixBecomesVisibleExactlyAtItsArrival) {
  const auto rows = replay(walk().imu_csv, "csv", tools::ReplayConfig{});
  std::vector<hal::AbsoluteFix> fixes;
  std::string err;
  CHECK_TRUE(tools::readFixes(walk().fixes_csv, fixes, err));
  std::size_t checked = 0;
  for (const tools::TrajectoryRow& r : rows) {
    if (r.fix_age_s < 0.0) continue;
    // Never a fix from the future, never older than latency + interval.
    CHECK(r.fix_age_s >= 2.0 - 1e-9 && r.fix_age_s < 3.0 - 1e-9);
    for (const hal::AbsoluteFix& f : fixes) {
      if (f.t_rx_us == r.t_us) {
        DOUBLES_EQUAL(2.0, r.fix_age_s, 1e-9);  // the fix captured 2 s ago is in this very row
        ++checked;
      }
    }
  }
  LONGS_EQUAL(29, checked);
  // Until the second fix has arrived there is no velocity: no position is published.
  for (const tools::TrajectoryRow& r : rows) CHECK_EQUAL(r.t_us >= 3'000'000, r.position_valid);
}

TEST(ReplayRunner, BaselinesUseOnlyTheArrivedFixes) {
  std::vector<hal::AbsoluteFix> fixes;
  std::string err;
  CHECK_TRUE(tools::readFixes(walk().fixes_csv, fixes, err));
  tools::ReplayConfig hold;
  hold.method = tools::ReplayMethod::kHold;
  const auto h = replay(walk().imu_csv, "csv", hold);
  tools::ReplayConfig cv;
  cv.method = tools::ReplayMethod::kConstantVelocity;
  const auto c = replay(walk().imu_csv, "csv", cv);
  for (std::size_t k = 0; k < h.size(); ++k) {
    if (!h[k].position_valid) {
      CHECK(h[k].t_us < 2'000'000);
      continue;
    }
    // The newest fix that has arrived: capture = t − 2 s rounded down to the second.
    const std::size_t i = static_cast<std::size_t>((h[k].t_us - 2'000'000) / 1'000'000);
    DOUBLES_EQUAL(fixes[i].p_n_m[0], h[k].p_n_m.x(), 1e-9);
    STRCMP_EQUAL("hold", h[k].status.c_str());
    if (c[k].position_valid) {
      const double dt = static_cast<double>(c[k].t_us - fixes[i].t_meas_us) * 1e-6;
      const double v = fixes[i].p_n_m[1] - fixes[i - 1].p_n_m[1];  // m per 1 s interval
      DOUBLES_EQUAL(fixes[i].p_n_m[1] + v * dt, c[k].p_n_m.y(), 1e-9);
    }
  }
  // The IMU buys an order of magnitude over both.
  const double imu = measure(replay(walk().imu_csv, "csv", tools::ReplayConfig{})).horizontal.mean_m;
  CHECK(imu * 5 < measure(c).horizontal.mean_m);
  CHECK(measure(c).horizontal.mean_m < measure(h).horizontal.mean_m);
}

TEST(ReplayRunner, TheFloatCoreFollowsTheDoubleOne) {
  tools::ReplayConfig f;
  f.use_float = true;
  const double d = measure(replay(walk().imu_bin, "mip", tools::ReplayConfig{})).horizontal.mean_m;
  const double s = measure(replay(walk().imu_bin, "mip", f)).horizontal.mean_m;
  DOUBLES_EQUAL(d, s, 0.01);
}

TEST(ReplayRunner, TheFilterBeatsThePapersMethodAndHoldingOnNoisyLateFixes) {
  // IRB-like fixes (0.3 m, 1°) every second, 2 s late: the paper's method resets to each noisy fix and
  // differences them; the error-state filter weighs them (docs/eskf.md).
  std::vector<tools::ReferencePose> truth;
  std::string err;
  CHECK_TRUE(tools::readReference(walk().truth_csv, truth, err));
  tools::FixPlan plan;
  plan.latency_s = 2.0;
  plan.sigma_pos_m = 0.3;
  plan.sigma_att_rad = M_PI / 180.0;
  const std::vector<hal::AbsoluteFix> noisy = tools::generateFixes(truth, plan);
  tools::ReplayConfig eskf;
  eskf.method = tools::ReplayMethod::kEskf;
  tools::ReplayConfig hold;
  hold.method = tools::ReplayMethod::kHold;
  tools::ReplaySummary s;
  const double e_eskf = measure(replay(walk().imu_csv, "csv", eskf, &s, &noisy)).horizontal.p67_m;
  const double e_paper = measure(replay(walk().imu_csv, "csv", tools::ReplayConfig{}, nullptr, &noisy)).horizontal.p67_m;
  const double e_hold = measure(replay(walk().imu_csv, "csv", hold, nullptr, &noisy)).horizontal.p67_m;
  eskf.use_float = true;
  const double e_float = measure(replay(walk().imu_csv, "csv", eskf, nullptr, &noisy)).horizontal.p67_m;
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) {
    std::printf("\n  2D 67 %%: eskf %.3f m (float %.3f), paper %.3f m, hold %.3f m", e_eskf, e_float, e_paper, e_hold);
  }
  CHECK(e_eskf < 0.7 * e_paper);
  CHECK(e_eskf < 0.7 * e_hold);
  DOUBLES_EQUAL(e_eskf, e_float, 0.05);
  LONGS_EQUAL(29, s.applied);
  CHECK(s.checkpoints > 29u);
  CHECK(s.jobs >= 29u);
}

TEST(ReplayRunner, FixesTheQueueRejectsAreCountedByReason) {
  std::vector<hal::AbsoluteFix> fixes(3);
  fixes[0].t_meas_us = 1'000'000;
  fixes[0].t_rx_us = 500'000;  // arrives before it was captured
  fixes[1].t_meas_us = 2'000'000;
  fixes[1].t_rx_us = 2'500'000;
  fixes[1].p_n_m = {NAN, 0, 0};
  fixes[2].t_meas_us = 3'000'000;
  fixes[2].t_rx_us = 3'100'000;
  tools::ReplaySummary s;
  replay(walk().imu_csv, "csv", tools::ReplayConfig{}, &s, &fixes);
  LONGS_EQUAL(1, s.queue_verdicts[static_cast<std::size_t>(core::FixVerdict::kCaptureAfterArrival)]);
  LONGS_EQUAL(1, s.queue_verdicts[static_cast<std::size_t>(core::FixVerdict::kNonFinite)]);
  LONGS_EQUAL(1, s.applied);
  const std::vector<std::string> lines = tools::summaryLines(s, 0.0);
  STRCMP_CONTAINS("3 in the file, 1 applied, 2 rejected", lines[1].c_str());
}

TEST(ReplayRunner, TheTablesRankTheConfigurationsAndSayWhatCouldNotRun) {
  tools::TableSpec spec;
  spec.input.files = {walk().imu_bin};
  spec.truth_path = walk().truth_csv;
  spec.intervals_s = {1.0, 5.0};
  spec.fixes.latency_s = 2.0;
  tools::TableResult r;
  std::string err;
  CHECK_TRUE_TEXT(tools::runTables(spec, r, nullptr, err), err.c_str());
  const auto& cases = r.cases;
  auto mean = [&](const char* id, std::size_t j) {
    for (std::size_t c = 0; c < cases.size(); ++c) {
      if (std::string(cases[c].id) == id) return r.cells[c][j].ran ? r.cells[c][j].eval.horizontal.mean_m : -1.0;
    }
    return -2.0;
  };
  CHECK(mean("table-3", 0) > 0.0);               // denoised (db4, level 7) before the replay
  CHECK(mean("table-5", 0) > 0.0);                // a MIP input has the device's attitude
  for (std::size_t j = 0; j < 2; ++j) {
    CHECK(mean("table-4", j) < mean("table-6", j));  // estimating the bias helps
    CHECK(mean("table-4", j) < mean("table-7", j));  // estimating the drift helps
    CHECK(mean("table-6", j) < mean("constant-velocity", j));
    CHECK(mean("constant-velocity", j) < mean("hold", j));
  }
  CHECK(mean("table-4", 0) < mean("table-4", 1));  // fixes every second beat fixes every five
  CHECK(mean("eskf", 0) > 0.0);
  const std::string md = tools::tablesMarkdown(spec, r);
  STRCMP_CONTAINS("### table-3: without bias estimation, with wavelet denoising", md.c_str());
  CHECK(tools::tablesCsv(spec, r).find("table-3,1,2D,0.") != std::string::npos);
  // From the CSV there is no device attitude: table-5 says so.
  spec.input.files = {walk().imu_csv};
  spec.intervals_s = {5.0};
  CHECK_TRUE(tools::runTables(spec, r, nullptr, err));
  STRCMP_CONTAINS("needs the device's attitude (a GX3-35 capture); this input has none",
                  tools::tablesMarkdown(spec, r).c_str());
  // --methods picks and orders the cases; the summary puts them side by side; an unknown one is an error.
  spec.case_ids = {"eskf", "hold"};
  CHECK_TRUE(tools::runTables(spec, r, nullptr, err));
  LONGS_EQUAL(2, r.cases.size());
  STRCMP_EQUAL("eskf", r.cases[0].id);
  STRCMP_CONTAINS("| eskf | the error-state filter", tools::tablesMarkdown(spec, r).c_str());
  CHECK(tools::tablesMarkdown(spec, r).find("### table-4") == std::string::npos);
  spec.case_ids = {"table-9"};
  CHECK_FALSE(tools::runTables(spec, r, nullptr, err));
  STRCMP_CONTAINS("unknown method 'table-9'", err.c_str());
}

TEST(ReplayRunner, TheSimulatedSensorAddsItsGradesErrorsToTheIdealSamples) {
  tools::SimulatedImuConfig cfg;
  cfg.motion = core::SyntheticMotion::stationary(0.3, 0.1, -0.2, Eigen::Vector3d::Zero());
  cfg.duration_us = 20 * hal::kUsPerS;
  tools::SimulatedImuSource ideal(cfg);
  cfg.grade = core::findSensorGrade("galaxy-s5");
  cfg.seed = 9;
  tools::SimulatedImuSource phone(cfg);
  hal::ImuSample a, b;
  Eigen::Vector3d mean_err = Eigen::Vector3d::Zero();
  int n = 0;
  while (ideal.poll(a) == hal::Status::kOk) {
    CHECK(phone.poll(b) == hal::Status::kOk);
    LONGS_EQUAL(a.t_meas_us, b.t_meas_us);
    LONGS_EQUAL(hal::kTimeUnknownUs, b.t_rx_us);
    for (int i = 0; i < 3; ++i) mean_err(i) += b.f_b_mps2[static_cast<std::size_t>(i)] - a.f_b_mps2[static_cast<std::size_t>(i)];
    ++n;
  }
  LONGS_EQUAL(2001, n);
  CHECK(phone.poll(b) == hal::Status::kDisconnected);
  mean_err /= n;
  // The mean error is the turn-on bias plus the slow instability (0.1 mg) plus the white noise's mean.
  for (int i = 0; i < 3; ++i) DOUBLES_EQUAL(phone.accelBias()[static_cast<std::size_t>(i)], mean_err(i), 0.005);
  CHECK(std::abs(phone.accelBias()[0]) > 1e-4);  // drawn from ±50 mg: not zero
}
