// The replay's throughput (docs/navigator.md): a one-hour simulated walk at 100 Hz (the GX3-35
// grade's errors) with a fix every second arriving 2 s late, replayed through the navigator in its timed
// loop: IMU samples per second including every rewind and replay, and the real-time factor. The input is in
// memory, so this is the navigator and loop alone; `irbnav replay` adds the file decoding and the CSV output
// (README, "Replay throughput").
#include <benchmark/benchmark.h>

#include <vector>

#include "irbnav/tools/fix_generator.hpp"
#include "irbnav/tools/replay_runner.hpp"
#include "irbnav/tools/simulated_imu_source.hpp"

namespace {

using namespace irbnav;

struct Hour {
  std::vector<hal::ImuSample> samples;
  std::vector<hal::AbsoluteFix> fixes;
};

const Hour& hour() {
  static const Hour h = [] {
    Hour out;
    tools::SimulatedImuConfig cfg;
    cfg.grade = core::findSensorGrade("gx3-35");
    cfg.duration_us = 3600 * hal::kUsPerS;
    tools::SimulatedImuSource src(cfg);
    std::vector<tools::ReferencePose> truth;
    hal::ImuSample s;
    while (src.poll(s) == hal::Status::kOk) {
      out.samples.push_back(s);
      truth.push_back({s.t_meas_us, src.truth().p_n_m, src.truth().q_nb});
    }
    tools::FixPlan plan;
    plan.interval_s = 1.0;
    plan.latency_s = 2.0;
    out.fixes = tools::generateFixes(truth, plan);
    return out;
  }();
  return h;
}

template <bool kFloat>
void BM_ReplayOneHour100Hz(benchmark::State& state) {
  const Hour& h = hour();
  std::uint64_t steps = 0;
  for (auto _ : state) {
    tools::ReplayConfig cfg;
    cfg.use_float = kFloat;
    tools::ReplayRunner runner(cfg, h.fixes);
    tools::TrajectoryRow row;
    for (const hal::ImuSample& s : h.samples) runner.onImu(s, row);
    benchmark::DoNotOptimize(row.p_n_m);
    steps = runner.summary().replay_steps_total;
  }
  const double n = static_cast<double>(h.samples.size());
  state.counters["samples_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["realtime_factor"] = benchmark::Counter(3600.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["replay_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_ReplayOneHour100Hz<false>)->Name("ReplayOneHour100Hz/double")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplayOneHour100Hz<true>)->Name("ReplayOneHour100Hz/float")->Unit(benchmark::kMillisecond);

}  // namespace
