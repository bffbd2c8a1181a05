// Cost of one fix arrival (rewind, re-estimate, replay) in steady state, and the memory it needs, for the
// paper's Navigator and the error-state FilterNavigator (docs/navigator.md, docs/eskf.md):
//  - 100 Hz IMU, a fix every 1 s arriving 2 s late (history 512 records);
//  - 100 Hz, 5 s late (the filter; history 1024, 16 checkpoints);
//  - 1000 Hz IMU, a fix every 1 s arriving 5 s late (history 8192 records).
// Each iteration feeds one fix interval of samples (not timed), then times the one onFix() call
// (manual timing). Counters: steps replayed per fix and per second, bytes of history (and checkpoints).
// BM_FilterPredict: the filter's cost per IMU sample (strapdown step plus its share of the 20 Hz
// covariance propagation), the live path's; /pedestrian with eskf-ped's aiding sources (their detectors
// per sample, their updates every 250 ms). BM_PedFilterFixArrival: a late fix's replay with them.
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "irbnav/core/filter_navigator.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/synthetic_motion.hpp"

namespace {

using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;

template <typename S, std::size_t NSamples>
struct Rig {
  using Samples = irbnav::core::SampleHistory<S, NSamples>;
  irbnav::core::SampleHistory<S, NSamples> samples;
  irbnav::core::FixHistory<S, 16> fixes;
  irbnav::core::Navigator<S> nav{irbnav::core::NavigatorConfig{}, samples, fixes};
  static constexpr std::size_t kExtraBytes = 0;
};

/// eskf-ped's aiding sources on (level walking, the walking speed's window, standstill, the walking
/// direction), or off (eskf).
irbnav::core::FilterNavigatorConfig filterConfig(bool pedestrian) {
  irbnav::core::FilterNavigatorConfig c;
  c.filter.pedestrian.level_walking = pedestrian;
  c.filter.pedestrian.walking_speed = pedestrian;
  c.filter.pedestrian.standstill = pedestrian;
  c.filter.pedestrian.walking_direction = pedestrian;
  return c;
}

template <typename S, std::size_t NSamples, bool Pedestrian = false>
struct FilterRig {
  using Samples = irbnav::core::SampleHistory<S, NSamples>;
  irbnav::core::SampleHistory<S, NSamples> samples;
  irbnav::core::FixHistory<S, 16> fixes;
  irbnav::core::CheckpointHistory<S, 16> checkpoints;
  irbnav::core::FilterNavigator<S> nav{filterConfig(Pedestrian), samples, fixes, checkpoints};
  static constexpr std::size_t kExtraBytes = irbnav::core::CheckpointHistory<S, 16>::kBytes;
};

template <typename RigT>
void fixArrival(benchmark::State& state, int rate_hz, irbnav::hal::DurationUs latency_us) {
  const irbnav::hal::DurationUs period_us = 1'000'000 / rate_hz;
  const SyntheticMotion motion = SyntheticMotion::handheldWalk();
  const SyntheticImu imu(motion, period_us, irbnav::hal::ImuKind::kRate, irbnav::core::kStandardGravityMps2);
  auto rig = std::make_unique<RigT>();
  std::int64_t k = 0;
  irbnav::hal::TimeUs next_capture = 500'000;
  auto feedUntil = [&](irbnav::hal::TimeUs t) {
    while (imu.timeOf(k) <= t) rig->nav.onImu(imu.sample(k++));
  };
  auto fixAt = [&](irbnav::hal::TimeUs tc) { return irbnav::core::exactFixOf(motion, tc, latency_us); };
  // Warm up: three fixes so that every later arrival solves the full 6×6 system.
  for (int i = 0; i < 3; ++i) {
    feedUntil(next_capture + latency_us);
    rig->nav.onFix(fixAt(next_capture));
    next_capture += 1'000'000;
  }
  std::uint64_t replayed = 0;
  for (auto _ : state) {
    feedUntil(next_capture + latency_us);
    const irbnav::hal::AbsoluteFix f = fixAt(next_capture);
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(rig->nav.onFix(f));
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    replayed += rig->nav.diagnostics().replay_steps_last;
    next_capture += 1'000'000;
  }
  state.counters["steps_per_fix"] = benchmark::Counter(static_cast<double>(replayed) / static_cast<double>(state.iterations()));
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(replayed), benchmark::Counter::kIsRate);
  state.counters["history_B"] = static_cast<double>(RigT::Samples::kBytes);
  state.counters["fixes_B"] = static_cast<double>(sizeof(rig->fixes));
  if (RigT::kExtraBytes != 0) state.counters["checkpoints_B"] = static_cast<double>(RigT::kExtraBytes);
  state.counters["worst_steps"] = static_cast<double>(rig->nav.diagnostics().replay_steps_max);
}

void BM_FixArrival_100Hz_2sLate_Float(benchmark::State& s) { fixArrival<Rig<float, 512>>(s, 100, 2'000'000); }
void BM_FixArrival_100Hz_2sLate_Double(benchmark::State& s) { fixArrival<Rig<double, 512>>(s, 100, 2'000'000); }
void BM_FixArrival_1000Hz_5sLate_Float(benchmark::State& s) { fixArrival<Rig<float, 8192>>(s, 1000, 5'000'000); }
void BM_FixArrival_1000Hz_5sLate_Double(benchmark::State& s) { fixArrival<Rig<double, 8192>>(s, 1000, 5'000'000); }
void BM_FilterFixArrival_100Hz_2sLate_Float(benchmark::State& s) { fixArrival<FilterRig<float, 512>>(s, 100, 2'000'000); }
void BM_FilterFixArrival_100Hz_2sLate_Double(benchmark::State& s) { fixArrival<FilterRig<double, 512>>(s, 100, 2'000'000); }
void BM_FilterFixArrival_100Hz_5sLate_Float(benchmark::State& s) { fixArrival<FilterRig<float, 1024>>(s, 100, 5'000'000); }
void BM_FilterFixArrival_100Hz_5sLate_Double(benchmark::State& s) { fixArrival<FilterRig<double, 1024>>(s, 100, 5'000'000); }
void BM_PedFilterFixArrival_100Hz_2sLate_Float(benchmark::State& s) {
  fixArrival<FilterRig<float, 512, true>>(s, 100, 2'000'000);
}
void BM_PedFilterFixArrival_100Hz_5sLate_Float(benchmark::State& s) {
  fixArrival<FilterRig<float, 1024, true>>(s, 100, 5'000'000);
}

template <typename S, bool Pedestrian>
void BM_FilterPredict(benchmark::State& state) {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), 10'000, irbnav::hal::ImuKind::kRate,
                         irbnav::core::kStandardGravityMps2);
  std::vector<irbnav::hal::ImuSample> samples;
  for (std::int64_t k = 0; k <= 6000; ++k) samples.push_back(imu.sample(k));
  irbnav::hal::AbsoluteFix f;
  f.t_meas_us = 0;
  f.has_attitude = true;
  for (auto _ : state) {
    irbnav::core::ErrorStateFilter<S> filter(filterConfig(Pedestrian).filter);
    filter.primeSample(samples[0]);
    filter.initialise(f);
    for (std::size_t k = 1; k < samples.size(); ++k) filter.predict(samples[k]);
    benchmark::DoNotOptimize(filter.state().p_n_m);
  }
  state.counters["ns_per_sample"] = benchmark::Counter(
      static_cast<double>(samples.size() - 1), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["checkpoint_B"] = static_cast<double>(sizeof(irbnav::core::FilterCheckpoint<S>));
}
BENCHMARK(BM_FilterPredict<float, false>)->Name("FilterPredict/float")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterPredict<double, false>)->Name("FilterPredict/double")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterPredict<float, true>)->Name("FilterPredict/pedestrian/float")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FilterPredict<double, true>)->Name("FilterPredict/pedestrian/double")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK(BM_FixArrival_100Hz_2sLate_Float)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FixArrival_100Hz_2sLate_Double)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FixArrival_1000Hz_5sLate_Float)->UseManualTime()->Iterations(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FixArrival_1000Hz_5sLate_Double)->UseManualTime()->Iterations(30)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterFixArrival_100Hz_2sLate_Float)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterFixArrival_100Hz_2sLate_Double)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterFixArrival_100Hz_5sLate_Float)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterFixArrival_100Hz_5sLate_Double)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PedFilterFixArrival_100Hz_2sLate_Float)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PedFilterFixArrival_100Hz_5sLate_Float)->UseManualTime()->Iterations(60)->Unit(benchmark::kMicrosecond);
