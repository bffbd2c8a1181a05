// The live run's deterministic part (docs/live.md): a simulated GX3-35's bytes arrive in uneven chunks on
// a rig clock 1,000 s off the device's; fixes come as signed datagrams stamped by a sender clock an hour off
// and drifting, 1.5 s after their capture, with forgeries, replays and a cut datagram among them. The live
// navigator rejects and counts the bad ones, stays on the truth, and its record (the capture and the fixes
// as delivered) replays through `irbnav replay`'s path to the same solution, bit for bit, for the paper's
// method and the filter.
#include "irbnav/tools/live_navigator.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>

#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/drivers/fixlink/fix_datagram.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "irbnav/tools/error_stats.hpp"
#include "irbnav/tools/walk_simulator.hpp"
#include "test_fix_key.hpp"
#include "tools_test_util.hpp"

#include "CppUTest/TestHarness.h"

using namespace irbnav;
namespace fl = irbnav::drivers::fixlink;

namespace {

constexpr hal::TimeUs kS = hal::kUsPerS;
constexpr hal::TimeUs kRigMinusDevice = 1000 * kS;   // the rig's clock at the device's t = 0
constexpr hal::TimeUs kSenderMinusRig = 3600 * kS;   // the phone's clock, an hour ahead ...
constexpr double kSenderSkewPpm = 80.0;              // ... and running fast

hal::TimeUs senderClock(hal::TimeUs rig_us) {
  return rig_us + kSenderMinusRig + static_cast<hal::TimeUs>(std::llround(static_cast<double>(rig_us) * kSenderSkewPpm * 1e-6));
}

struct Recorder final : tools::LiveSink {
  std::vector<tools::TrajectoryRow> rows;
  std::vector<std::string> fix_rows;
  std::vector<std::string> verdicts;
  void onSolution(const tools::TrajectoryRow& row, hal::TimeUs) override { rows.push_back(row); }
  void onFixDelivered(const hal::AbsoluteFix& f) override {
    fix_rows.push_back(tools::formatFixRow(f, tools::FixPrecision::kExact));
  }
  void onDatagram(std::span<const std::uint8_t>, std::size_t, hal::TimeUs, const char* verdict) override {
    verdicts.emplace_back(verdict);
  }
};

struct LiveRun {
  tools::SimResult walk;
  Recorder rec;
  std::string fixes_path;
  tools::LiveFixCounters counters;
  std::array<std::uint64_t, static_cast<std::size_t>(fl::IngestVerdict::kCount)> verdicts{};
};

// Plays the simulated walk into a LiveNavigator the way the live loop would.
void runLive(tools::ReplayMethod method, LiveRun& run) {
  tools::SimSpec spec;
  spec.duration_s = 40.0;
  spec.out_dir = irbnav::test::scratchDir() + "/live-walk";
  spec.fixes.interval_s = 1.0;
  spec.fixes.latency_s = 1.5;
  spec.fixes.sigma_pos_m = 0.05;
  spec.fixes.sigma_att_rad = 0.005;
  std::string err;
  CHECK_TRUE_TEXT(tools::simulateWalk(spec, run.walk, err), err.c_str());
  std::vector<hal::AbsoluteFix> truth_fixes;
  CHECK_TRUE_TEXT(tools::readFixes(run.walk.fixes_csv, truth_fixes, err), err.c_str());
  std::ifstream in(run.walk.imu_bin, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(bytes.size() > 100'000);

  const platform::posix::HmacSha256Authenticator auth(irbnav::test::testFixKey(1));
  const platform::posix::HmacSha256Authenticator attacker(irbnav::test::testFixKey(2));
  tools::LiveConfig cfg;
  cfg.replay.method = method;
  tools::LiveNavigator live(cfg, auth, run.rec);

  // Bytes in chunks of 1-300, each arriving 1-4 ms after the device time of its last byte (1 byte ≈ 87 µs
  // at 115,200 baud: the device time of byte k is its packet's, the packets 10 ms apart).
  core::Pcg32 rng(42);
  const double bytes_per_s = static_cast<double>(bytes.size()) / (spec.duration_s + 0.01);
  std::size_t at = 0, next_fix = 0;
  std::uint64_t seq = 1;
  std::array<std::uint8_t, fl::kFixDatagramBytes> last_good{};
  auto send = [&](std::span<const std::uint8_t> d, std::size_t true_length, hal::TimeUs t) {
    ++run.verdicts[static_cast<std::size_t>(live.onFixDatagram(d, true_length, t))];
  };
  while (at < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(1 + rng.next() % 300, bytes.size() - at);
    at += n;
    const hal::TimeUs device_us = static_cast<hal::TimeUs>(static_cast<double>(at) / bytes_per_s * 1e6);
    const hal::TimeUs rig_us = kRigMinusDevice + device_us + 1000 + static_cast<hal::TimeUs>(rng.next() % 3000);
    live.onDeviceBytes(std::span<const std::uint8_t>(bytes.data() + at - n, n), rig_us);
    // Fixes whose arrival (device time) has passed go out now, signed in the sender's clock.
    while (next_fix < truth_fixes.size() && truth_fixes[next_fix].t_rx_us <= device_us) {
      const hal::AbsoluteFix& t = truth_fixes[next_fix++];
      fl::FixDatagram d;
      d.sequence = seq++;
      d.t_capture_us = senderClock(kRigMinusDevice + t.t_meas_us);
      d.t_send_us = senderClock(rig_us - 500);  // 0.5 ms on the wire
      d.p_n_m = t.p_n_m;
      d.has_attitude = true;
      for (std::size_t i = 0; i < 4; ++i) d.q_nb[i] = static_cast<float>(t.q_nb[i]);
      d.sigma_pos_m = static_cast<float>(t.sigma_pos_m);
      d.sigma_att_rad = static_cast<float>(t.sigma_att_rad);
      std::array<std::uint8_t, fl::kFixDatagramBytes> b{};
      if (next_fix % 7 == 0) {  // a forgery first: another key, a position 5 m off
        fl::FixDatagram forged = d;
        forged.p_n_m[0] += 5.0;
        fl::encodeFixDatagram(forged, attacker, b);
        send(b, b.size(), rig_us);
      }
      fl::encodeFixDatagram(d, auth, b);
      send(b, b.size(), rig_us);
      if (next_fix % 5 == 0) send(last_good, last_good.size(), rig_us);  // the previous one, replayed
      if (next_fix % 11 == 0) send(std::span<const std::uint8_t>(b.data(), 64), 300, rig_us);  // cut to the buffer
      last_good = b;
    }
  }
  live.finish();
  run.counters = live.fixCounters();
  run.fixes_path = irbnav::test::scratchDir() + "/live-fixes.csv";
  std::ofstream out(run.fixes_path);
  out << "# recorded live\n" << tools::kFixesHeader << "\n";
  for (const std::string& r : run.rec.fix_rows) out << r << "\n";
}

std::vector<tools::TrajectoryRow> replayRecord(tools::ReplayMethod method, const LiveRun& run,
                                               const std::string& fixes_path) {
  std::vector<hal::AbsoluteFix> fixes;
  std::string err;
  CHECK_TRUE_TEXT(tools::readFixes(fixes_path, fixes, err), err.c_str());
  auto in = tools::openImuInput(tools::InputOptions{{run.walk.imu_bin}, "mip", false}, err);
  CHECK_TEXT(in != nullptr, err.c_str());
  tools::ReplayConfig cfg;
  cfg.method = method;
  tools::ReplayRunner runner(cfg, fixes);
  std::vector<tools::TrajectoryRow> rows;
  CHECK_TRUE_TEXT(tools::replayInput(*in, runner, nullptr, &rows, nullptr, err), err.c_str());
  return rows;
}

}  // namespace

TEST_GROUP(LiveNavigator){};

TEST(LiveNavigator, BadDatagramsAreCountedAndTheRecordReplaysBitForBit) {
  for (tools::ReplayMethod method : {tools::ReplayMethod::kImu, tools::ReplayMethod::kEskfPed}) {
    LiveRun run;
    runLive(method, run);
    const auto count = [&](fl::IngestVerdict v) { return run.verdicts[static_cast<std::size_t>(v)]; };
    CHECK(count(fl::IngestVerdict::kAccepted) >= 37);  // 41 fixes, the last few after the walk's end
    CHECK_EQUAL(count(fl::IngestVerdict::kAccepted), run.counters.delivered + run.counters.before_imu);
    CHECK_EQUAL(0u, run.counters.before_imu);
    CHECK(count(fl::IngestVerdict::kBadTag) >= 5);
    CHECK(count(fl::IngestVerdict::kReplayed) >= 7);
    CHECK(count(fl::IngestVerdict::kBadLength) >= 3);
    CHECK_EQUAL(0u, count(fl::IngestVerdict::kCaptureOutOfBounds));  // the sender's clock was estimated
    CHECK_EQUAL(run.rec.fix_rows.size(), run.counters.delivered);

    const std::vector<tools::TrajectoryRow> replayed = replayRecord(method, run, run.fixes_path);
    CHECK_EQUAL(run.rec.rows.size(), replayed.size());
    std::size_t differing = 0;
    for (std::size_t k = 0; k < replayed.size() && k < run.rec.rows.size(); ++k) {
      const tools::TrajectoryRow& a = run.rec.rows[k];
      const tools::TrajectoryRow& b = replayed[k];
      const bool same = a.t_us == b.t_us && a.position_valid == b.position_valid && a.p_n_m == b.p_n_m &&
                        a.v_n_mps == b.v_n_mps && a.q_nb.coeffs() == b.q_nb.coeffs() && a.fix_age_s == b.fix_age_s &&
                        a.status == b.status;
      differing += same ? 0u : 1u;
    }
    CHECK_EQUAL(0u, differing);

    // And three clocks cost nothing: the live solution is as good as a replay of the simulator's own fixes,
    // on the device's clock from the start.
    std::vector<tools::ReferencePose> truth;
    std::string err;
    CHECK_TRUE(tools::readReference(run.walk.truth_csv, truth, err));
    tools::EvalResult live_ev, sim_ev;
    CHECK_TRUE_TEXT(tools::evaluate(truth, run.rec.rows, 0, live_ev, err), err.c_str());
    CHECK_TRUE_TEXT(tools::evaluate(truth, replayRecord(method, run, run.walk.fixes_csv), 0, sim_ev, err), err.c_str());
    std::printf("%s: 2D mean live %.3f m, replay of the simulator's fixes %.3f m\n", tools::replayMethodName(method),
                live_ev.horizontal.mean_m, sim_ev.horizontal.mean_m);
    CHECK(live_ev.horizontal.mean_m < 1.05 * sim_ev.horizontal.mean_m + 0.01);
  }
}
