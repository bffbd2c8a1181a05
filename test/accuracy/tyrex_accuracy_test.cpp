// The real walks (../shared/data/tyrex/, SOURCE.md) through the whole chain: import (time alignment, units,
// the rotation convention), fixes sampled from the motion capture, the replay on the virtual clock, and the
// paper's statistics. The bounds are the numbers of docs/accuracy.md with a margin of about 40 %, so a
// regression of the method, the importer or the replay fails here; the paper's targets are held exactly, on
// the median walk. Prints every figure it checks.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "irbnav/core/carrying_mode.hpp"
#include "irbnav/tools/error_stats.hpp"
#include "irbnav/tools/fix_generator.hpp"
#include "irbnav/tools/lever_arm.hpp"
#include "irbnav/tools/replay_runner.hpp"
#include "irbnav/tools/step_count.hpp"
#include "irbnav/tools/tyrex_import.hpp"

#include "CppUTest/TestHarness.h"

using namespace irbnav;

namespace {

struct Bounds {
  const char* walk;
  const char* platform;   // ios | android
  double mean_1s, p67_2s, mean_5s;  // latency 0, exact fixes
  double mean_1s_late;              // latency 2 s
};

// The 2D figures measured for docs/accuracy.md (table-4: the paper's method), × ~1.4.
constexpr Bounds kWalks[] = {
    {"Thibaud_iPhone5_NoDist_Texting", "ios", 0.11, 0.48, 5.0, 1.8},
    {"Thibaud_iPhone5_NoDist_Swinging", "ios", 0.15, 1.1, 11.5, 2.4},
    {"Thibaud_Nexus5_NoDist_Texting", "android", 0.06, 0.26, 3.2, 1.1},
};

double replayWalk(const tools::TyrexImport& w, tools::ReplayMethod method, double interval_s, double latency_s,
                  tools::EvalResult& ev, double sigma_pos_m = 0.0, double sigma_att_rad = 0.0,
                  double after_s = 0.0, double outlier_fraction = 0.0,
                  const std::array<float, 3>& lever_b_m = {0.0f, 0.0f, 0.0f}) {
  std::vector<tools::ReferencePose> truth;
  std::string err;
  CHECK_TRUE_TEXT(tools::readReference(w.truth_csv, truth, err), err.c_str());
  tools::FixPlan plan;
  plan.interval_s = interval_s;
  plan.latency_s = latency_s;
  plan.sigma_pos_m = sigma_pos_m;
  plan.sigma_att_rad = sigma_att_rad;
  plan.outlier_fraction = outlier_fraction;  // a wrong scene match: 5 m and 20° off, its σ unchanged
  plan.outlier_pos_m = 5.0;
  plan.outlier_att_deg = 20.0;
  tools::ReplayConfig cfg;
  cfg.method = method;
  cfg.filter.filter.fix_lever_arm_b_m = lever_b_m;
  tools::ReplayRunner runner(cfg, tools::generateFixes(truth, plan));
  auto in = tools::openImuInput(tools::InputOptions{{w.imu_csv}, "csv", false}, err);
  CHECK_TEXT(in != nullptr, err.c_str());
  std::vector<tools::TrajectoryRow> rows;
  CHECK_TRUE_TEXT(tools::replayInput(*in, runner, nullptr, &rows, nullptr, err), err.c_str());
  CHECK_TRUE_TEXT(tools::evaluate(truth, rows, truth.front().t_us + hal::secondsToDuration(after_s), ev, err),
                  err.c_str());
  return ev.horizontal.mean_m;
}

// The walks' folder; false (the test says it is skipped) when ../shared/data is absent.
bool tyrexRoot(std::string& root) {
  root = std::string(IRBNAV_SHARED_DATA_DIR) + "/tyrex/";
  if (std::filesystem::exists(root)) return true;
  std::printf("\nSKIPPED TyrexAccuracy: %s not found (../shared/data is absent)\n", root.c_str());
  return false;
}

std::string scratchFor(const char* walk) {
  return std::filesystem::temp_directory_path().string() + "/irbnav-accuracy-" + walk;
}

bool importWalk(const std::string& root, const char* platform, const char* walk, tools::TyrexImport& w,
                bool estimate_lags = false) {
  std::string err;
  const std::string out = scratchFor(walk) + (estimate_lags ? "-lags" : "");
  const bool ok = tools::importTyrex(root + platform + "/" + walk, root + "qualisys/" + walk + ".mat", out,
                                     platform::phone::TyrexGyro::kRaw, w, err, estimate_lags);
  CHECK_TRUE_TEXT(ok, err.c_str());
  return ok;
}

// The error-state filter's 2D 67 % figures of docs/accuracy.md (its defaults, tuned on the iPhone texting
// walk), × ~1.4: IRB-like fixes (0.3 m, 1°) 2 s late at 1 and 2 s, exact on-time fixes at 1 and 2 s; and
// eskf-ped's with IRB-like fixes at 1 and 5 s.
struct FilterBounds {
  const char* walk;
  const char* platform;
  double irb_1s, irb_2s, exact_1s, exact_2s;
  double ped_irb_1s, ped_irb_5s;  // eskf-ped, IRB-like fixes 2 s late
};
constexpr FilterBounds kFilterWalks[] = {
    {"Thibaud_iPhone5_NoDist_Texting", "ios", 1.3, 1.6, 0.05, 0.15, 1.0, 2.0},
    {"Thibaud_iPhone5_NoDist_Swinging", "ios", 2.2, 2.8, 0.09, 0.18, 1.9, 5.2},
    {"Thibaud_Nexus5_NoDist_Texting", "android", 0.92, 1.13, 0.027, 0.07, 0.67, 1.35},
};

}  // namespace

TEST_GROUP(TyrexAccuracy){};

TEST(TyrexAccuracy, TheErrorStateFilterOnTheRealWalksMeetsItsDocumentedFigures) {
  std::string root;
  if (!tyrexRoot(root)) return;
  const double att = 3.14159265358979323846 / 180.0;
  for (const FilterBounds& b : kFilterWalks) {
    tools::TyrexImport w;
    if (!importWalk(root, b.platform, b.walk, w)) continue;
    tools::EvalResult i1, i2, x1, x2, paper, hold, ped1, ped5;
    replayWalk(w, tools::ReplayMethod::kEskfPed, 1.0, 2.0, ped1, 0.3, att);
    replayWalk(w, tools::ReplayMethod::kEskfPed, 5.0, 2.0, ped5, 0.3, att);
    replayWalk(w, tools::ReplayMethod::kEskf, 1.0, 2.0, i1, 0.3, att);
    replayWalk(w, tools::ReplayMethod::kEskf, 2.0, 2.0, i2, 0.3, att);
    replayWalk(w, tools::ReplayMethod::kEskf, 1.0, 0.0, x1);
    replayWalk(w, tools::ReplayMethod::kEskf, 2.0, 0.0, x2);
    replayWalk(w, tools::ReplayMethod::kImu, 1.0, 2.0, paper, 0.3, att);
    replayWalk(w, tools::ReplayMethod::kHold, 1.0, 2.0, hold, 0.3, att);
    std::printf("\n%s, eskf 2D 67 %%: IRB-like 2 s late %.3f m (1 s), %.3f m (2 s); exact on time %.3f m (1 s), "
                "%.3f m (2 s); at IRB 1 s the paper's method %.3f m, hold %.3f m\n",
                b.walk, i1.horizontal.p67_m, i2.horizontal.p67_m, x1.horizontal.p67_m, x2.horizontal.p67_m,
                paper.horizontal.p67_m, hold.horizontal.p67_m);
    std::printf("  eskf-ped, IRB-like 2 s late: %.3f m (1 s), %.3f m (5 s)\n", ped1.horizontal.p67_m,
                ped5.horizontal.p67_m);
    CHECK(ped1.horizontal.p67_m < b.ped_irb_1s);
    CHECK(ped5.horizontal.p67_m < b.ped_irb_5s);
    // The constraints help on every walk, the swinging one included (they pause while it swings).
    CHECK(ped1.horizontal.p67_m < i1.horizontal.p67_m);
    CHECK(i1.horizontal.p67_m < b.irb_1s);
    CHECK(i2.horizontal.p67_m < b.irb_2s);
    CHECK(x1.horizontal.p67_m < b.exact_1s);
    CHECK(x2.horizontal.p67_m < b.exact_2s);
    CHECK(i1.horizontal.p67_m < hold.horizontal.p67_m);    // the filter beats holding the last fix
    CHECK(i1.horizontal.p67_m < 0.5 * paper.horizontal.p67_m);  // and halves the paper's method at least
    std::filesystem::remove_all(scratchFor(b.walk));
  }
}

// eskf-ped with its defaults (chosen by scripts/accuracy_cv.py) on all 24 walks of the shared Tyrex set
// (docs/accuracy.md): the real-time 2D error at 67 %, median over the walks, once the third fix has
// arrived, at fix intervals of 1 / 2 / 5 s, for IRB-like fixes (0.3 m, 1°) 2 s late, exact fixes on time,
// exact fixes 2 s late, and IRB-like fixes 2 s late of which 5 % are 5 m and 20° off (a wrong scene match),
// against docs/accuracy.md's figures (× 1.15) and against holding the last fix. Each walk's fixes carry the
// lever arm calibrated on its phone's other walks, as in the cross-validation.
// The held-out figures of the cross-validation are the script's to report (docs/accuracy.md); this test
// keeps the defaults from moving unnoticed.
namespace {

struct CvSetting {
  const char* name;
  double latency_s, sigma_pos_m, sigma_att_deg, outliers;
  double figure_m[3];    // docs/accuracy.md, eskf-ped's defaults, median over the 24 walks
  double max_ratio[3];   // of holding the last fix's median
};

// The walks of the shared set: every folder of ios/ and android/ with its mocap file.
std::vector<std::pair<std::string, std::string>> allWalks(const std::string& root) {
  std::vector<std::pair<std::string, std::string>> walks;
  for (const char* platform : {"ios", "android"}) {
    const std::filesystem::path dir = root + platform;
    if (!std::filesystem::exists(dir)) continue;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (std::filesystem::exists(root + "qualisys/" + name + ".mat")) walks.emplace_back(platform, name);
    }
  }
  std::sort(walks.begin(), walks.end());
  return walks;
}

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string phoneOf(const std::string& walk) { return walk.substr(0, walk.find('_', walk.find('_') + 1)); }

// Each walk's lever arm as scripts/accuracy_cv.py gives it: irbnav lever-arm on every walk, then for each walk
// the per-axis median of its phone's other walks' estimates (docs/eskf.md, "Lever arm").
// An imported walk's reference and its IMU samples as rates.
void readWalk(const tools::TyrexImport& w, std::vector<tools::ReferencePose>& truth, std::vector<hal::ImuSample>& imu) {
  std::string err;
  CHECK_TRUE_TEXT(tools::readReference(w.truth_csv, truth, err), err.c_str());
  auto in = tools::openImuInput(tools::InputOptions{{w.imu_csv}, "csv", false}, err);
  CHECK_TEXT(in != nullptr, err.c_str());
  CHECK_TRUE_TEXT(tools::readRateSamples(*in, imu, err), err.c_str());
}

std::vector<std::array<float, 3>> calibratedLeverArms(const std::string& root,
                                                      const std::vector<std::pair<std::string, std::string>>& walks) {
  std::vector<std::array<double, 3>> own(walks.size());
  std::vector<bool> ok(walks.size(), false);
  for (std::size_t k = 0; k < walks.size(); ++k) {
    tools::TyrexImport w;
    if (!importWalk(root, walks[k].first.c_str(), walks[k].second.c_str(), w)) continue;
    std::vector<tools::ReferencePose> truth;
    std::vector<hal::ImuSample> imu;
    readWalk(w, truth, imu);
    const tools::LeverArmEstimate l = tools::estimateLeverArm(imu, truth);
    CHECK_TEXT(l.ok, l.why.c_str());  // every walk of the set rotates enough
    ok[k] = l.ok;
    for (int a = 0; a < 3; ++a) own[k][static_cast<std::size_t>(a)] = l.reference_from_imu_b_m(a);
    std::filesystem::remove_all(scratchFor(walks[k].second.c_str()));
  }
  std::vector<std::array<float, 3>> used(walks.size());
  for (std::size_t k = 0; k < walks.size(); ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      std::vector<double> others;
      for (std::size_t j = 0; j < walks.size(); ++j) {
        if (j != k && ok[j] && phoneOf(walks[j].second) == phoneOf(walks[k].second)) others.push_back(own[j][a]);
      }
      used[k][a] = others.empty() ? 0.0f : static_cast<float>(medianOf(others));
    }
  }
  return used;
}

}  // namespace

TEST(TyrexAccuracy, ThePedestrianFilterOnThe24WalksHoldsItsFigures) {
  std::string root;
  if (!tyrexRoot(root)) return;
  constexpr CvSetting kSettings[] = {
      {"IRB-like fixes, 2 s late", 2.0, 0.3, 1.0, 0.0, {0.692, 0.806, 1.132}, {0.55, 0.6, 0.65}},
      {"exact fixes, on time", 0.0, 0.0, 0.0, 0.0, {0.026, 0.077, 0.46}, {0.2, 0.2, 0.45}},
      {"exact fixes, 2 s late", 2.0, 0.0, 0.0, 0.0, {0.234, 0.349, 0.77}, {0.25, 0.3, 0.55}},
      {"IRB-like fixes, 2 s late, 5 % outliers", 2.0, 0.3, 1.0, 0.05, {0.728, 0.917, 1.219}, {0.6, 0.65, 0.75}},
  };
  constexpr double kIntervals[3] = {1.0, 2.0, 5.0};
  const auto walks = allWalks(root);
  CHECK_EQUAL(24u, walks.size());
  constexpr int kNumSettings = 4;
  std::vector<double> ped[kNumSettings][3], hold[kNumSettings][3];  // [setting][interval], one value per walk
  std::size_t within[kNumSettings][3] = {}, with_radius[kNumSettings][3] = {};  // rows, pooled over the walks
  const std::vector<std::array<float, 3>> levers = calibratedLeverArms(root, walks);
  for (std::size_t k = 0; k < walks.size(); ++k) {
    const auto& [platform, walk] = walks[k];
    tools::TyrexImport w;
    if (!importWalk(root, platform.c_str(), walk.c_str(), w)) continue;
    for (int s = 0; s < kNumSettings; ++s) {
      for (int i = 0; i < 3; ++i) {
        const CvSetting& st = kSettings[s];
        const double after_s = 2.0 * kIntervals[i] + st.latency_s;  // the third fix's arrival
        const double att = st.sigma_att_deg * 3.14159265358979323846 / 180.0;
        tools::EvalResult ev, h;
        replayWalk(w, tools::ReplayMethod::kEskfPed, kIntervals[i], st.latency_s, ev, st.sigma_pos_m, att, after_s,
                   st.outliers, levers[k]);
        replayWalk(w, tools::ReplayMethod::kHold, kIntervals[i], st.latency_s, h, st.sigma_pos_m, att, after_s,
                   st.outliers);
        ped[s][i].push_back(ev.horizontal.p67_m);
        hold[s][i].push_back(h.horizontal.p67_m);
        within[s][i] += ev.rows_within_radius;
        with_radius[s][i] += ev.rows_with_radius;
        CHECK_EQUAL(ev.rows_used, ev.rows_with_radius);  // every measured row has a radius
      }
    }
    std::filesystem::remove_all(scratchFor(walk.c_str()));
  }
  for (int s = 0; s < kNumSettings; ++s) {
    std::printf("\neskf-ped, %s, median of %zu walks, 2D 67 %%:", kSettings[s].name, ped[s][0].size());
    for (int i = 0; i < 3; ++i) {
      const double m = medianOf(ped[s][i]);
      const double h = medianOf(hold[s][i]);
      std::printf(" %.3f m (%g s; documented %.3g; hold %.3f, ratio %.2f)", m, kIntervals[i],
                  kSettings[s].figure_m[i], h, m / h);
      CHECK(m <= 1.15 * kSettings[s].figure_m[i]);
      CHECK(m <= kSettings[s].max_ratio[i] * h);
    }
    // The 95 % radius (docs/accuracy.md, "Uncertainty"): the true 2D error inside it for 90-98 % of the rows.
    std::printf("\n  within the 95 %% radius:");
    for (int i = 0; i < 3; ++i) {
      const double share = static_cast<double>(within[s][i]) / static_cast<double>(with_radius[s][i]);
      std::printf(" %.1f %% (%g s)", 100.0 * share, kIntervals[i]);
      CHECK(share >= 0.90 && share <= 0.98);
    }
  }
  std::printf("\n");
}

// How each walk was carried, detected from its IMU alone (core/carrying_mode.hpp), against its label:
// Texting and AR are steady in front, Phoning at the ear, Swinging in the swinging hand. The detector's
// thresholds come from the motions (docs/eskf.md, "Carrying mode"), not from a fit to these walks' labels.
TEST(TyrexAccuracy, TheCarryingModeDetectedOnThe24WalksIsTheirLabel) {
  std::string root;
  if (!tyrexRoot(root)) return;
  const auto walks = allWalks(root);
  CHECK_EQUAL(24u, walks.size());
  using core::CarryingMode;
  std::size_t right[4] = {}, all[4] = {};  // by label, pooled over the walks
  for (const auto& [platform, walk] : walks) {
    tools::TyrexImport w;
    if (!importWalk(root, platform.c_str(), walk.c_str(), w)) continue;
    const std::string mode_label = walk.substr(walk.rfind('_') + 1);
    const CarryingMode label = mode_label == "Phoning"    ? CarryingMode::kAtEar
                               : mode_label == "Swinging" ? CarryingMode::kSwinging
                                                          : CarryingMode::kSteady;
    std::string err;
    auto in = tools::openImuInput(tools::InputOptions{{w.imu_csv}, "csv", false}, err);
    CHECK_TEXT(in != nullptr, err.c_str());
    core::CarryingModeDetector<float> detector;  // as on the rig
    std::size_t count[4] = {};
    tools::InputEvent e;
    while (in->next(e)) {
      if (e.kind == tools::InputEvent::Kind::kImu) ++count[static_cast<int>(detector.update(e.imu))];
    }
    const std::size_t known = count[1] + count[2] + count[3];
    const int majority = count[1] >= count[2] && count[1] >= count[3] ? 1 : (count[2] >= count[3] ? 2 : 3);
    std::printf("\n%s (%s): steady %.1f %%, at the ear %.1f %%, swinging %.1f %% of %zu samples", walk.c_str(),
                core::carryingModeName(label), 100.0 * count[1] / known, 100.0 * count[2] / known,
                100.0 * count[3] / known, known);
    CHECK(known > 10'000);
    CHECK_EQUAL(static_cast<int>(label), majority);
    right[static_cast<int>(label)] += count[static_cast<int>(label)];
    all[static_cast<int>(label)] += known;
    std::filesystem::remove_all(scratchFor(walk.c_str()));
  }
  for (int m = 1; m <= 3; ++m) {
    const double share = static_cast<double>(right[m]) / static_cast<double>(all[m]);
    std::printf("\n%s walks: %.1f %% of their samples detected as such", core::carryingModeName(static_cast<CarryingMode>(m)),
                100.0 * share);
    CHECK(share >= 0.9);
  }
  std::printf("\n");
}

// The steps detected from each walk's accelerometer (core/step_detector.hpp) against the phone's vertical
// bounces in its motion capture (tools/nav/step_count.hpp), over the capture's stretches without dropouts. The
// detector's thresholds come from the strikes' size (docs/eskf.md, "Steps"), not from a fit to these counts.
// The walks carried steady, at the ear and swinging: per walk 0.7-1.2 of the reference's count, per mode
// pooled 0.8-1.1, and most steps dated within 0.15 s of a reference step. The AR walks barely walk (0.1-0.3
// m/s, looking around): under 0.2 steps a second detected, against the reference's noise.
TEST(TyrexAccuracy, TheStepsDetectedOnThe24WalksAreTheMotionCapturesBounces) {
  std::string root;
  if (!tyrexRoot(root)) return;
  const auto walks = allWalks(root);
  CHECK_EQUAL(24u, walks.size());
  const char* modes[] = {"Texting", "Phoning", "Swinging", "AR"};
  tools::StepComparison pooled[4];
  const tools::StepCountOptions options;
  for (const auto& [platform, walk] : walks) {
    tools::TyrexImport w;
    if (!importWalk(root, platform.c_str(), walk.c_str(), w)) continue;
    std::vector<tools::ReferencePose> truth;
    std::vector<hal::ImuSample> imu;
    readWalk(w, truth, imu);
    const tools::StepComparison c = tools::compareSteps(tools::detectSteps(imu, options.detector), truth, options);
    const std::string label = walk.substr(walk.rfind('_') + 1);
    const int m = static_cast<int>(std::find(std::begin(modes), std::end(modes), label) - std::begin(modes));
    CHECK_TEXT(m < 4, walk.c_str());
    const tools::SpeedFromSteps v = tools::speedFromSteps(imu, truth, options);
    std::printf("\n%s: %zu steps detected, %zu in the reference over %.1f s; %zu dated within 0.15 s; speed rms "
                "about its median %.3f m/s, about %.2f m x the cadence %.3f m/s",
                walk.c_str(), c.imu_steps, c.reference_steps, c.compared_s, c.matched, v.rms_about_median_mps,
                v.step_length_m, v.rms_about_steps_mps);
    CHECK(c.compared_s > 25.0);
    if (m < 3) {
      const double ratio = static_cast<double>(c.imu_steps) / static_cast<double>(c.reference_steps);
      CHECK_TEXT(ratio >= 0.7 && ratio <= 1.2, walk.c_str());
    } else {
      CHECK_TEXT(c.imu_cadence_hz < 0.2, walk.c_str());
    }
    pooled[m].imu_steps += c.imu_steps;
    pooled[m].reference_steps += c.reference_steps;
    pooled[m].matched += c.matched;
    std::filesystem::remove_all(scratchFor(walk.c_str()));
  }
  for (int m = 0; m < 3; ++m) {
    const double ratio = static_cast<double>(pooled[m].imu_steps) / static_cast<double>(pooled[m].reference_steps);
    const double dated = static_cast<double>(pooled[m].matched) / static_cast<double>(pooled[m].imu_steps);
    std::printf("\n%s walks: %zu steps detected, %zu in the reference (%.2f); %.0f %% dated within 0.15 s", modes[m],
                pooled[m].imu_steps, pooled[m].reference_steps, ratio, 100.0 * dated);
    CHECK(ratio >= 0.8 && ratio <= 1.1);
    CHECK(dated >= 0.75);
  }
  std::printf("\n");
}

TEST(TyrexAccuracy, ThePapersMethodOnTheThreeRealWalksMeetsTheDocumentedFigures) {
  std::string root;
  if (!tyrexRoot(root)) return;
  for (const Bounds& b : kWalks) {
    tools::TyrexImport w;
    std::string err;
    const std::string out = std::filesystem::temp_directory_path().string() + "/irbnav-accuracy-" + b.walk;
    CHECK_TRUE_TEXT(tools::importTyrex(root + b.platform + "/" + b.walk, root + "qualisys/" + b.walk + ".mat", out,
                                       platform::phone::TyrexGyro::kRaw, w, err),
                    err.c_str());
    tools::EvalResult e1, e2, e5, late, hold;
    replayWalk(w, tools::ReplayMethod::kImu, 1.0, 0.0, e1);
    replayWalk(w, tools::ReplayMethod::kImu, 2.0, 0.0, e2);
    replayWalk(w, tools::ReplayMethod::kImu, 5.0, 0.0, e5);
    replayWalk(w, tools::ReplayMethod::kImu, 1.0, 2.0, late);
    replayWalk(w, tools::ReplayMethod::kHold, 1.0, 0.0, hold);
    std::printf("\n%s: 2D mean 1 s %.3f m, 67 %% 2 s %.3f m, mean 5 s %.3f m; 1 s at 2 s latency %.3f m; hold 1 s %.3f m\n",
                b.walk, e1.horizontal.mean_m, e2.horizontal.p67_m, e5.horizontal.mean_m, late.horizontal.mean_m,
                hold.horizontal.mean_m);
    CHECK(e1.horizontal.mean_m < b.mean_1s);
    CHECK(e2.horizontal.p67_m < b.p67_2s);
    CHECK(e5.horizontal.mean_m < b.mean_5s);
    CHECK(late.horizontal.mean_m < b.mean_1s_late);
    CHECK(e1.horizontal.mean_m * 3 < hold.horizontal.mean_m);  // the IMU buys a factor of three at least
    CHECK(e1.rows_used > 10'000);
    std::filesystem::remove_all(out);
  }
}

// Each stream's lag behind the motion (method-notes.md: 10-25 ms on an aligned clock), estimated against the
// motion capture and taken off at import: the lags must be found with a high correlation, and taking them off
// must improve the paper's method by a quarter at least at 1 and 2 s (docs/accuracy.md: by a third to two
// thirds) without making the pedestrian filter worse.
TEST(TyrexAccuracy, TakingEachStreamsLagOffImprovesThePapersMethodOnEveryWalk) {
  std::string root;
  if (!tyrexRoot(root)) return;
  for (const Bounds& b : kWalks) {
    tools::TyrexImport plain, lagged;
    if (!importWalk(root, b.platform, b.walk, plain) || !importWalk(root, b.platform, b.walk, lagged, true)) continue;
    CHECK(lagged.lags_estimated);
    const tools::LagEstimate& a = lagged.lags.accel;
    const tools::LagEstimate& g = lagged.lags.gyro;
    std::printf("\n%s: lags accelerometer %s, gyroscope %s\n", b.walk, tools::describeLag(a).c_str(),
                tools::describeLag(g).c_str());
    CHECK(a.ok && g.ok);
    CHECK(a.lag_us >= 5'000 && a.lag_us <= 40'000);
    CHECK(g.lag_us >= 5'000 && g.lag_us <= 40'000);
    CHECK(a.r > 0.9 && g.r > 0.9);
    tools::EvalResult p1, p2, l1, l2, ped_p, ped_l;
    replayWalk(plain, tools::ReplayMethod::kImu, 1.0, 0.0, p1);
    replayWalk(plain, tools::ReplayMethod::kImu, 2.0, 0.0, p2);
    replayWalk(lagged, tools::ReplayMethod::kImu, 1.0, 0.0, l1);
    replayWalk(lagged, tools::ReplayMethod::kImu, 2.0, 0.0, l2);
    replayWalk(plain, tools::ReplayMethod::kEskfPed, 1.0, 0.0, ped_p);
    replayWalk(lagged, tools::ReplayMethod::kEskfPed, 1.0, 0.0, ped_l);
    std::printf("  the paper's method, 2D mean: %.3f -> %.3f m (1 s), %.3f -> %.3f m (2 s); eskf-ped %.3f -> %.3f m (1 s)\n",
                p1.horizontal.mean_m, l1.horizontal.mean_m, p2.horizontal.mean_m, l2.horizontal.mean_m,
                ped_p.horizontal.mean_m, ped_l.horizontal.mean_m);
    CHECK(l1.horizontal.mean_m < 0.75 * p1.horizontal.mean_m);
    CHECK(l2.horizontal.mean_m < 0.75 * p2.horizontal.mean_m);
    CHECK(ped_l.horizontal.mean_m < 1.02 * ped_p.horizontal.mean_m);
    std::filesystem::remove_all(scratchFor(b.walk));
    std::filesystem::remove_all(scratchFor(b.walk) + "-lags");
  }
}

// Unplugs: 1 s of IMU cut out every 10 s (from 15 s) of each walk. Across such a gap the strapdown coasts
// at the last velocity (StrapdownConfig::max_coast_us); holding the position instead (max_coast_us = 0)
// leaves it a walker's second behind until the next fix. Fixes every 2 s, on time: coasting must beat holding
// for the paper's method on every walk, and for eskf-ped over the walks, never costing it more than 10 % on one,
// and eskf-ped stay within 0.8 m.
namespace {

double replayWithUnplugs(const tools::TyrexImport& w, tools::ReplayMethod method, hal::DurationUs max_coast_us,
                         std::size_t& gaps) {
  std::vector<tools::ReferencePose> truth;
  std::string err;
  CHECK_TRUE_TEXT(tools::readReference(w.truth_csv, truth, err), err.c_str());
  auto in = tools::openImuInput(tools::InputOptions{{w.imu_csv}, "csv", false}, err);
  CHECK_TEXT(in != nullptr, err.c_str());
  std::vector<tools::InputEvent> all, kept;
  CHECK_TRUE_TEXT(tools::readAllEvents(*in, all, err), err.c_str());
  for (const tools::InputEvent& e : all) {
    const hal::TimeUs t = e.imu.t_meas_us;
    if (t >= 15 * hal::kUsPerS && (t - 15 * hal::kUsPerS) % (10 * hal::kUsPerS) < hal::kUsPerS) continue;
    kept.push_back(e);
  }
  tools::FixPlan plan;
  plan.interval_s = 2.0;
  tools::ReplayConfig cfg;
  cfg.method = method;
  cfg.nav.strapdown.max_coast_us = max_coast_us;
  cfg.filter.filter.strapdown.max_coast_us = max_coast_us;
  tools::ReplayRunner runner(cfg, tools::generateFixes(truth, plan));
  tools::MemoryImuInput mem(kept);
  std::vector<tools::TrajectoryRow> rows;
  CHECK_TRUE_TEXT(tools::replayInput(mem, runner, nullptr, &rows, nullptr, err), err.c_str());
  tools::EvalResult ev;
  CHECK_TRUE_TEXT(tools::evaluate(truth, rows, truth.front().t_us, ev, err), err.c_str());
  gaps = all.size() - kept.size();
  return ev.horizontal.mean_m;
}

}  // namespace

TEST(TyrexAccuracy, AcrossUnplugsCoastingBeatsHoldingThePosition) {
  std::string root;
  if (!tyrexRoot(root)) return;
  double ped_hold_sum = 0.0, ped_coast_sum = 0.0;
  for (const Bounds& b : kWalks) {
    tools::TyrexImport w;
    if (!importWalk(root, b.platform, b.walk, w)) continue;
    std::size_t cut = 0;
    const double paper_hold = replayWithUnplugs(w, tools::ReplayMethod::kImu, 0, cut);
    const double paper_coast = replayWithUnplugs(w, tools::ReplayMethod::kImu, 2 * hal::kUsPerS, cut);
    const double ped_hold = replayWithUnplugs(w, tools::ReplayMethod::kEskfPed, 0, cut);
    const double ped_coast = replayWithUnplugs(w, tools::ReplayMethod::kEskfPed, 2 * hal::kUsPerS, cut);
    std::printf("\n%s, 1 s unplugs every 10 s (%zu samples cut), fixes every 2 s: 2D mean, the paper's method "
                "%.3f m held -> %.3f m coasted; eskf-ped %.3f -> %.3f m\n",
                b.walk, cut, paper_hold, paper_coast, ped_hold, ped_coast);
    CHECK(cut > 500u);
    CHECK(paper_coast < paper_hold);
    // eskf-ped coasts at the walking speed's window velocity (the swinging phone's own is the swing's),
    // and its window starts again after the gap. With the walking direction it recovers a held position at
    // the next fix nearly as well on the swinging walk (0.339 m held, 0.361 m coasted; without the direction
    // 0.448 and 0.393 m), so there coasting may cost a little.
    CHECK(ped_coast < 1.1 * ped_hold);
    ped_hold_sum += ped_hold;
    ped_coast_sum += ped_coast;
    // The filter's variances grow by the unmeasured motion across a gap, so the next fix is fused, not
    // gated: 0.25-0.46 m (before that growth, the swinging walk was 5.7 m with fixes gated).
    CHECK(ped_coast < 0.8);
    std::filesystem::remove_all(scratchFor(b.walk));
  }
  CHECK(ped_coast_sum < ped_hold_sum);
}
