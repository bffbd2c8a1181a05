// One strapdown step, float and double, from rate samples and from increment samples. The samples are
// generated before timing; each iteration is one Strapdown::step() on the next of 1000 prepared samples.
// Run: build/host-release/bench/irbnav_bench (Debian's libbenchmark always prints a DEBUG warning).
#include <vector>

#include <benchmark/benchmark.h>

#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/synthetic_motion.hpp"

namespace {

using irbnav::core::Strapdown;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;
using irbnav::hal::ImuKind;
using irbnav::hal::ImuSample;

std::vector<ImuSample> makeSamples(ImuKind kind) {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), 10'000, kind, 9.80665);
  std::vector<ImuSample> out;
  for (std::int64_t k = 1; k <= 1000; ++k) out.push_back(imu.sample(k));
  return out;
}

template <typename S>
void stepBenchmark(benchmark::State& state, ImuKind kind) {
  const std::vector<ImuSample> samples = makeSamples(kind);
  Strapdown<S> sd;
  std::size_t i = 0;
  irbnav::hal::TimeUs t_offset = 0;
  for (auto _ : state) {
    ImuSample s = samples[i];
    s.t_meas_us += t_offset;
    benchmark::DoNotOptimize(sd.step(s));
    benchmark::DoNotOptimize(sd.state().p_n_m.data());
    if (++i == samples.size()) {  // wrap around in time: keep stepping forwards
      i = 0;
      t_offset += 10'000'000;
      sd.forgetSamples();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_StrapdownStepRateFloat(benchmark::State& s) { stepBenchmark<float>(s, ImuKind::kRate); }
void BM_StrapdownStepRateDouble(benchmark::State& s) { stepBenchmark<double>(s, ImuKind::kRate); }
void BM_StrapdownStepIncrementFloat(benchmark::State& s) { stepBenchmark<float>(s, ImuKind::kIncrement); }
void BM_StrapdownStepIncrementDouble(benchmark::State& s) { stepBenchmark<double>(s, ImuKind::kIncrement); }

}  // namespace

BENCHMARK(BM_StrapdownStepRateFloat);
BENCHMARK(BM_StrapdownStepRateDouble);
BENCHMARK(BM_StrapdownStepIncrementFloat);
BENCHMARK(BM_StrapdownStepIncrementDouble);
