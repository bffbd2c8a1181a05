// `irbnav emulate --link PATH`: a 3DM-GX3-35 on a pseudo-terminal (tools/gx3_emulator), answering the MIP
// commands and streaming from a synthetic motion, a capture or a recorded walk, with faults injected on request.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/tools/gx3_sources.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"
#include "irbnav/tools/pty_emulator.hpp"

namespace irbnav::tools {

namespace {

struct EmulateOptions {
  std::string link;
  std::uint32_t baud = 115200;
  std::string motion = "walk";
  std::string capture;
  double duration_s = 0.0;
  std::uint32_t drop_every = 0;
  std::uint32_t corrupt_every = 0;
  double stall_at_s = -1.0, stall_for_s = 0.5;
  double hangup_at_s = -1.0, hangup_for_s = 1.0;
  std::string model_number = "6225-4220";
  std::string truth_out;
  std::string origin_out;
  std::string imu;    ///< A recorded walk's IMU file (any format `replay` reads) ...
  std::string truth;  ///< ... and its reference trajectory, written to truth_out on the emulator's clock.
};

core::SyntheticMotion motionNamed(const std::string& name) {
  if (name == "circle") return core::SyntheticMotion::circle(5.0, 1.0);
  if (name == "stationary") return core::SyntheticMotion::stationary(0.7, 0.0, 0.0, Eigen::Vector3d::Zero());
  if (name == "coning") return core::SyntheticMotion::coning(0.1, 2.0 * M_PI);
  if (name == "courtyard") return core::SyntheticMotion::courtyardWalk();
  return core::SyntheticMotion::handheldWalk();
}

// The motion's truth at 100 Hz from t = 0 (the emulator's start) for `duration_s`: a reference trajectory
// (docs/formats.md) on the walk's clock, whose t = 0 is origin_mono_us on CLOCK_MONOTONIC.
bool writeTruth(const core::SyntheticMotion& motion, double duration_s, hal::TimeUs origin_mono_us,
                const std::string& path, std::string& err) {
  std::vector<ReferencePose> poses;
  for (hal::TimeUs t = 0; t <= hal::secondsToDuration(duration_s); t += 10'000) {
    const core::MotionTruth m = motion.at(hal::durationToSeconds(t), core::kStandardGravityMps2);
    ReferencePose p;
    p.t_us = t;
    p.p_n_m = m.p_n_m;
    p.q_nb = m.q_nb;
    poses.push_back(p);
  }
  return writeReference(path, poses,
                        fmt::format("irbnav emulate: the emulated motion's truth; t = 0 at CLOCK_MONOTONIC {} µs",
                                    origin_mono_us),
                        err);
}

// A recorded walk: its rate samples, and its reference moved to the emulator's clock (t = 0 at the first
// sample) into `truth_out`. False with `err`.
bool loadWalk(const EmulateOptions& o, hal::TimeUs origin_mono_us, std::vector<hal::ImuSample>& samples,
              std::string& err) {
  InputOptions in;
  in.files = {o.imu};
  std::unique_ptr<ImuInput> input = openImuInput(in, err);
  if (input == nullptr || !readRateSamples(*input, samples, err)) return false;
  if (samples.empty()) {
    err = o.imu + ": no rate sample";
    return false;
  }
  if (o.truth_out.empty()) return true;
  std::vector<ReferencePose> truth;
  if (!readReference(o.truth, truth, err)) return false;
  std::vector<ReferencePose> moved;
  for (ReferencePose p : truth) {
    p.t_us -= samples.front().t_meas_us;
    if (p.t_us >= 0) moved.push_back(p);
  }
  return writeReference(o.truth_out, moved,
                        fmt::format("irbnav emulate: the truth of {} (from {}); t = 0 at its first IMU sample, at "
                                    "CLOCK_MONOTONIC {} µs",
                                    o.imu, o.truth, origin_mono_us),
                        err);
}

int runEmulate(const EmulateOptions& o) {
  if (!o.imu.empty() && !o.capture.empty()) {
    fmt::print(stderr, "irbnav emulate: --imu and --capture are two sources: give one\n");
    return 2;
  }
  if (!o.truth_out.empty() && !o.imu.empty() && o.truth.empty()) {
    fmt::print(stderr, "irbnav emulate: --truth-out with --imu needs the walk's --truth\n");
    return 2;
  }
  if ((!o.truth_out.empty() || !o.origin_out.empty()) && (o.duration_s <= 0 || !o.capture.empty())) {
    fmt::print(stderr, "irbnav emulate: --truth-out and --origin-out need a synthetic motion or --imu, and --duration\n");
    return 2;
  }
  std::unique_ptr<CaptureGx3Source> capture;
  std::unique_ptr<SyntheticGx3Source> synthetic;
  std::unique_ptr<RecordedGx3Source> walk;
  drivers::gx3::Gx3ModelSource* source = nullptr;
  std::string err;
  if (!o.imu.empty()) {
    const hal::TimeUs origin_us = hal::monotonicNow();
    std::vector<hal::ImuSample> samples;
    if (!loadWalk(o, origin_us, samples, err)) {
      fmt::print(stderr, "irbnav emulate: {}\n", err);
      return 1;
    }
    fmt::print("streaming {} samples ({:.1f} s) of {}\n", samples.size(),
               hal::durationToSeconds(samples.back().t_meas_us - samples.front().t_meas_us), o.imu);
    walk = std::make_unique<RecordedGx3Source>(std::move(samples), origin_us);
    source = walk.get();
    if (!o.origin_out.empty() && !writeTextFile(o.origin_out, fmt::format("{}\n", origin_us), err)) {
      fmt::print(stderr, "irbnav emulate: {}\n", err);
      return 1;
    }
  } else if (!o.capture.empty()) {
    capture = std::make_unique<CaptureGx3Source>();
    if (!capture->load(o.capture, err)) {
      fmt::print(stderr, "irbnav emulate: {}\n", err);
      return 1;
    }
    fmt::print("replaying {} AHRS packets of {}\n", capture->packets(), o.capture);
    source = capture.get();
  } else {
    const hal::TimeUs origin_us = hal::monotonicNow();
    synthetic = std::make_unique<SyntheticGx3Source>(motionNamed(o.motion), GeoOrigin{}, origin_us);
    source = synthetic.get();
    if (!o.truth_out.empty() && !writeTruth(motionNamed(o.motion), o.duration_s, origin_us, o.truth_out, err)) {
      fmt::print(stderr, "irbnav emulate: {}\n", err);
      return 1;
    }
    // Written last, so a reader that sees it finds the truth complete.
    if (!o.origin_out.empty() && !writeTextFile(o.origin_out, fmt::format("{}\n", origin_us), err)) {
      fmt::print(stderr, "irbnav emulate: {}\n", err);
      return 1;
    }
  }
  drivers::gx3::Gx3ModelIdentity id;
  id.model_number = o.model_number.c_str();
  id.baud = o.baud;
  PtyEmulatorConfig cfg;
  cfg.link_path = o.link;
  cfg.baud = o.baud;
  cfg.faults.drop_every_nth_byte = o.drop_every;
  cfg.faults.corrupt_every_nth_packet = o.corrupt_every;
  if (o.stall_at_s >= 0) {
    cfg.faults.stall_at_us = hal::secondsToDuration(o.stall_at_s);
    cfg.faults.stall_for_us = hal::secondsToDuration(o.stall_for_s);
  }
  if (o.hangup_at_s >= 0) {
    cfg.hangup_at_us = hal::secondsToDuration(o.hangup_at_s);
    cfg.hangup_for_us = hal::secondsToDuration(o.hangup_for_s);
  }
  PtyEmulator emu(*source, id, cfg);
  if (!emu.open(err)) {
    fmt::print(stderr, "irbnav emulate: {}\n", err);
    return 1;
  }
  fmt::print("emulating a 3DM-GX3-35 (model number {}) on {}, linked as {}, paced at {} baud\n", o.model_number,
             emu.slaveName(), o.link, o.baud);
  fmt::print("libserialport refuses ptys as such: open it as /dev/../../..{} with the modem-line shim "
             "(docs/decisions/0005-bench-tests-on-pseudo-terminals.md)\n",
             o.link);
  std::fflush(stdout);
  platform::posix::installInterruptHandler();
  std::atomic<bool> stop{false};
  std::thread watcher([&]() {
    const hal::TimeUs end = o.duration_s > 0 ? hal::monotonicNow() + hal::secondsToDuration(o.duration_s) : INT64_MAX;
    while (!platform::posix::interruptRequested() && hal::monotonicNow() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    stop.store(true);
  });
  const bool ok = emu.run(stop, err);
  stop.store(true);
  watcher.join();
  const auto& m = emu.model();
  const auto& c = emu.counters();
  fmt::print("commands {} ({} ACK, {} NACK); AHRS packets {}, GPS packets {}; bytes out {}; injected: {} bytes "
             "dropped, {} checksums corrupted, {} hang-ups; {} lost while hung up; {} output overflow\n",
             m.commands, m.acks, m.nacks, m.ahrs_packets, m.gps_packets, c.bytes_written, m.bytes_dropped,
             m.packets_corrupted, c.hangups, c.bytes_lost_hung_up, m.output_overflow);
  if (!ok) {
    fmt::print(stderr, "irbnav emulate: {}\n", err);
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addEmulateCommand(CLI::App& app) {
  auto opts = std::make_shared<EmulateOptions>();
  CLI::App* cmd = app.add_subcommand("emulate", "Behave like a 3DM-GX3-35 on a pseudo-terminal, for bench tests");
  cmd->add_option("--link", opts->link, "Absolute path of the symlink to create to the pty (the port to open)")
      ->required()
      ->check([](const std::string& p) { return !p.empty() && p[0] == '/' ? std::string() : "must be an absolute path"; });
  cmd->add_option("--baud", opts->baud, "Line rate the output is paced at (0 = unpaced)")
      ->check(CLI::IsMember({0, 9600, 19200, 115200, 230400, 460800, 921600}))
      ->capture_default_str();
  cmd->add_option("--motion", opts->motion, "Synthetic motion streamed")
      ->check(CLI::IsMember({"walk", "courtyard", "circle", "stationary", "coning"}))
      ->capture_default_str();
  cmd->add_option("--truth-out", opts->truth_out, "Write the motion's truth (a reference CSV, t = 0 at the start) for --duration");
  cmd->add_option("--origin-out", opts->origin_out, "Write the CLOCK_MONOTONIC µs of the motion's t = 0 (for send-fix --t0-mono-us)");
  cmd->add_option("--capture", opts->capture, "Stream the AHRS values of this capture instead")->check(CLI::ExistingFile);
  cmd->add_option("--imu", opts->imu, "Stream this recorded walk's rate samples instead (an IMU file replay reads)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--truth", opts->truth, "The walk's reference trajectory, for --truth-out (moved to t = 0 at its first sample)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", opts->duration_s, "Seconds to run (default: until Ctrl-C)")->check(finiteRange(0.0, 1e7));
  cmd->add_option("--drop-every", opts->drop_every, "Fault: drop every Nth output byte");
  cmd->add_option("--corrupt-every", opts->corrupt_every, "Fault: corrupt the checksum of every Nth data packet");
  cmd->add_option("--stall-at", opts->stall_at_s, "Fault: stop the output at this time, s");
  cmd->add_option("--stall-for", opts->stall_for_s, "... for this long, s")->capture_default_str();
  cmd->add_option("--hangup-at", opts->hangup_at_s, "Fault: hang up the line (unplug) at this time, s");
  cmd->add_option("--hangup-for", opts->hangup_for_s, "... and replug after this long, s")->capture_default_str();
  cmd->add_option("--model-number", opts->model_number, "Model number reported (to test the model check)")
      ->capture_default_str();
  cmd->footer("Runs until Ctrl-C or --duration, then prints what it did. Exit code 0, 1 on an error, 2 on bad usage.");
  return [opts]() { return runEmulate(*opts); };
}

}  // namespace irbnav::tools
