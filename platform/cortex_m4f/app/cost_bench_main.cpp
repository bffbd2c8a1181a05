// The cost bench image (docs/firmware.md, "Cost on the MCU"): the firmware's composition (rig_navigators.hpp,
// with the firmware's loop configuration) fed a 100 Hz synthetic walk with IRB-like fixes every 1 s, 1, 2 or
// 5 s late, each loop step (onImu, then step) timed on the board clock. Run under qemu with `-icount shift=0`
// the virtual clock advances 1 ns per instruction, so a microsecond is 1,000 instructions: the image prints,
// per latency, the instructions of a loop step without a replay (mean), of the steps a late fix's replay takes
// (their sum less as many plain steps: the replay's cost), and of the worst step. cost_bench.sh turns them into
// the CPU load on a 168 MHz Cortex-M4F. Exits with the number of failed checks (every fix applied, no restart).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "../board/systick_clock.hpp"
#include "irbnav/core/synthetic_motion.hpp"
#include "irbnav/hal/clock.hpp"
#include "rig_navigators.hpp"

extern "C" void initialise_monitor_handles(void);
extern "C" void irbnavBoardEarlyInit(void) { initialise_monitor_handles(); }
extern "C" void irbnavBoardExit(int code) { std::exit(code); }

namespace {

namespace m4 = irbnav::platform::cortex_m4f;
using irbnav::hal::DurationUs;
using irbnav::hal::TimeUs;

constexpr int kSamples = 3'000;  // 30 s at 100 Hz
constexpr int kFixes = 27;       // captured at 0.5, 1.5, ... 26.5 s

alignas(m4::RigNavigators) unsigned char g_storage[sizeof(m4::RigNavigators)];  // one rig at a time, no heap

struct Cost {
  std::uint64_t plain_us = 0, plain_steps = 0;    // steps with no replay work
  std::uint64_t replay_us = 0, replay_steps = 0;  // steps that worked on a replay
  DurationUs worst_us = 0;
  unsigned fixes = 0, restarts = 0;
};

Cost run(DurationUs latency_us, std::uint64_t replay_steps_per_loop_step) {
  const irbnav::core::NavLoopConfig loop{10'000, 10'000, replay_steps_per_loop_step, 4};
  auto* rig = new (g_storage) m4::RigNavigators(irbnav::core::NavigatorConfig{}, irbnav::core::FilterNavigatorConfig{},
                                               loop);
  const irbnav::core::SyntheticMotion m = irbnav::core::SyntheticMotion::handheldWalk();
  const irbnav::core::SyntheticImu imu(m, 10'000, irbnav::hal::ImuKind::kRate, irbnav::core::kStandardGravityMps2);
  Cost c;
  int next_fix = 0;
  for (int k = 0; k <= kSamples; ++k) {
    const irbnav::hal::ImuSample s = imu.sample(k);
    if (next_fix < kFixes) {
      const TimeUs tc = 500'000 + 1'000'000 * static_cast<TimeUs>(next_fix);
      if (tc + latency_us <= s.t_meas_us) {
        irbnav::hal::AbsoluteFix f = irbnav::core::exactFixOf(m, tc, latency_us);
        f.sigma_pos_m = 0.3;
        f.sigma_att_rad = 0.01745;
        f.sequence = static_cast<std::uint32_t>(next_fix++);
        rig->pushFix(f);
      }
    }
    const bool busy_before = rig->busy();
    const std::uint64_t replays_before = rig->filter().diagnostics().fixes_applied;
    const TimeUs t0 = irbnav::hal::monotonicNow();
    rig->onImu(s);
    rig->step(s.t_meas_us);
    const DurationUs dt = irbnav::hal::monotonicNow() - t0;
    const bool replayed = busy_before || rig->busy() || rig->filter().diagnostics().fixes_applied != replays_before;
    if (k >= 200) {  // after the start-up
      (replayed ? c.replay_us : c.plain_us) += static_cast<std::uint64_t>(dt);
      ++(replayed ? c.replay_steps : c.plain_steps);
      if (dt > c.worst_us) c.worst_us = dt;
    }
  }
  c.fixes = static_cast<unsigned>(rig->filter().diagnostics().fixes_applied);
  c.restarts = static_cast<unsigned>(rig->filter().diagnostics().filter_restarts);
  rig->~RigNavigators();
  return c;
}

}  // namespace

int main() {
  m4::startSysTick(25'000'000u);
  std::printf("cost bench: the firmware's rig (filter + paper's navigator), 100 Hz, fixes every 1 s; "
              "kilo-instructions under -icount shift=0\n");
  int failed = 0;
  // The replay budget per navigator and loop step: the firmware's (firmware_main.cpp, kReplayStepsPerLoopStep)
  // and the former 1,000, which replays a whole late fix in one step.
  for (const std::uint64_t budget : {m4::kReplayStepsPerLoopStep, std::uint64_t{1'000}}) {
    for (const DurationUs latency_us : {1'000'000, 2'000'000, 5'000'000}) {
      const Cost c = run(latency_us, budget);
      const std::uint64_t plain = c.plain_steps > 0 ? c.plain_us * 1000 / c.plain_steps : 0;  // instructions
      // A replay's cost: the replaying steps' instructions beyond as many plain steps, per fix.
      const std::uint64_t all = c.replay_us * 1000, base = plain * c.replay_steps;
      const unsigned measured_fixes = c.fixes > 2 ? c.fixes - 2 : 1;  // the first two arrive in the start-up
      std::printf("budget %lu, latency %lu s: step %lu instructions (%lu plain steps), replay %lu instructions per "
                  "fix (%lu steps), worst step %lu instructions; %u fixes applied, %u restarts\n",
                  static_cast<unsigned long>(budget), static_cast<unsigned long>(latency_us / 1'000'000),
                  static_cast<unsigned long>(plain), static_cast<unsigned long>(c.plain_steps),
                  static_cast<unsigned long>((all > base ? all - base : 0) / measured_fixes),
                  static_cast<unsigned long>(c.replay_steps), static_cast<unsigned long>(c.worst_us * 1000), c.fixes,
                  c.restarts);
      const auto due = static_cast<unsigned>(kFixes) - static_cast<unsigned>(latency_us / 1'000'000);
      failed += c.restarts != 0 || c.fixes + 1 < due ? 1 : 0;
    }
  }
  std::printf("cost bench: %d failed\n", failed);
  return failed;
}
