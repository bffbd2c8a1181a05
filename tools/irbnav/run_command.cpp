// `irbnav run`: the rig live (docs/live.md). A GX3-35 on a serial port, fixes from the fix link
// (UDP on loopback, optionally a Unix socket), the navigator on the device clock, the solution published
// over UDP, an optional record that `irbnav replay` replays bit for bit. The loop ticks on the monotonic
// clock; between ticks it waits for fix datagrams, so a fix is stamped the moment it arrives.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "stream_lag_options.hpp"
#include "filter_options.hpp"
#include "plausibility_options.hpp"
#include "gx3_streaming.hpp"
#include "live_sources.hpp"
#include "irbnav/tools/duration_histogram.hpp"
#include "irbnav/core/loop_schedule.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "irbnav/platform/posix/process_stats.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/platform/posix/realtime.hpp"
#include "irbnav/tools/live_navigator.hpp"
#include "irbnav/tools/solution_stream.hpp"

namespace irbnav::tools {

namespace {

namespace fl = drivers::fixlink;
namespace px = platform::posix;

struct RunOptions {
  LiveSourceOptions src;  ///< --port, --baud, --rate, --increments, or --imu, --format
  std::string key;
  std::string fix_listen = "127.0.0.1:5600";
  std::string fix_socket;
  bool allow_remote = false;
  std::string sender_clock = "estimate";
  double clock_offset_s = 0.0;
  std::string method = "eskf-ped";
  std::string scalar = "double";
  double horizon_s = 30.0;
  std::uint64_t budget_steps = 20'000;
  double loop_hz = 100.0;
  std::string solution_to;
  std::string solution_format = "json";
  std::vector<double> nmea_origin;
  double solution_hz = 10.0;
  std::string record;
  std::uint64_t record_max_rejected = 10'000;
  PlausibilityOptions limits;
  double duration_s = 0.0;
  bool quiet = false;
  int realtime = 0;
  FilterOptions filter;
};

// What the live run writes: the record's files and the solution datagrams.
class RunOutputs final : public LiveSink {
 public:
  TextWriter solution, fixes, datagrams;
  px::DatagramSocket stream;
  bool streaming = false;
  std::string format = "json";
  core::GeodeticPoint origin{};
  std::uint64_t sent = 0, send_errors = 0;

  void onSolution(const TrajectoryRow& row, hal::TimeUs) override {
    if (solution.isOpen()) solution.line(formatTrajectoryRow(row));
  }
  void onFixDelivered(const hal::AbsoluteFix& f) override {
    if (fixes.isOpen()) fixes.line(formatFixRow(f, FixPrecision::kExact));
  }
  /// A flood of rejected datagrams (unauthenticated, replayed, malformed) would grow the record without bound:
  /// beyond this many, rejected ones are counted, not recorded (accepted ones, which the rate limit bounds and
  /// fixes.csv mirrors, always are).
  std::uint64_t max_rejected_recorded = 10'000;  // --record-max-rejected
  std::uint64_t rejected_recorded = 0, rejected_not_recorded = 0;

  void onDatagram(std::span<const std::uint8_t> bytes, std::size_t true_length, hal::TimeUs t_rx_host_us,
                  const char* verdict) override {
    if (!datagrams.isOpen()) return;
    if (std::string_view(verdict) != "accepted") {
      if (rejected_recorded >= max_rejected_recorded) {
        ++rejected_not_recorded;
        return;
      }
      ++rejected_recorded;
    }
    std::string hex;
    hex.reserve(bytes.size() * 2);
    for (std::uint8_t b : bytes) hex += fmt::format("{:02x}", b);
    datagrams.line(fmt::format("{:.6f},{},{},{}", static_cast<double>(t_rx_host_us) * 1e-6, verdict, true_length, hex));
  }
  void publish(const SolutionMessage& m) {
    if (!streaming) return;
    std::array<std::uint8_t, kSolutionBinaryBytes> record{};
    std::string text;
    std::span<const std::uint8_t> datagram;
    if (format == "binary") {
      encodeSolutionBinary(m, record);
      datagram = record;
    } else {
      if (format == "nmea") {
        // UTC of the solution: the wall clock now, less the solution's age on the monotonic clock.
        const double now_utc_s =
            std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
        text = formatSolutionNmea(m, origin, now_utc_s - hal::durationToSeconds(hal::monotonicNow() - m.t_mono_us));
      } else {
        text = formatSolutionJson(m) + "\n";
      }
      datagram = std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
    }
    if (stream.send(datagram)) {
      ++sent;
    } else {
      ++send_errors;  // nobody listening (ECONNREFUSED): the stream is lossy by design
    }
  }
};

std::string replayCommand(const RunOptions& o, const LiveSource& source) {
  return fmt::format("irbnav replay {} --fixes fixes.csv --method {} --scalar {} --horizon-s {} --budget-steps {}{}{} "
                     "--out replayed.csv",
                     source.replayInputArguments(), o.method, o.scalar, o.horizon_s, o.budget_steps,
                     plausibilityArguments(o.limits), leverArmArguments(o.filter));
}

int runLive(const RunOptions& o) {
  // Usage first (exit 2), before any file or socket is touched.
  if (const std::string why = leverArmMethodError(o.filter, o.method); !why.empty()) {
    fmt::print(stderr, "irbnav run: {}\n", why);
    return 2;
  }
  if (int(!o.src.port.empty()) + int(!o.src.imu.empty()) + int(!o.src.phone_listen.empty()) != 1) {
    fmt::print(stderr, "irbnav run: give one of --port (a GX3-35), --phone-listen (a phone's stream) or --imu (a "
                       "recording released in real time)\n");
    return 2;
  }
  if (!o.src.port.empty() && (o.src.accel_lag_us != 0 || o.src.gyro_lag_us != 0)) {
    fmt::print(stderr, "irbnav run: --accel-lag-ms and --gyro-lag-ms apply to a phone's samples: the GX3-35's "
                       "streams share one device clock\n");
    return 2;
  }
  if (o.solution_format == "nmea") {
    if (o.nmea_origin.size() != 3) {
      fmt::print(stderr, "irbnav run: --solution-format nmea needs --nmea-origin LAT,LON,H (the ENU frame's origin)\n");
      return 2;
    }
    if (!(std::fabs(o.nmea_origin[0]) <= 90.0) || !(std::fabs(o.nmea_origin[1]) <= 180.0)) {
      fmt::print(stderr, "irbnav run: --nmea-origin: latitude within ±90° and longitude within ±180° expected\n");
      return 2;
    }
  }
  std::string err;
  // The fix link's sockets.
  std::vector<std::unique_ptr<px::DatagramSocket>> inputs;
  for (const std::string& spec : {o.fix_listen, o.fix_socket}) {
    if (spec.empty()) continue;
    px::DatagramEndpoint at;
    auto s = std::make_unique<px::DatagramSocket>();
    if (!px::parseDatagramEndpoint(spec, at, err) || !s->bind(at, o.allow_remote, err)) {
      fmt::print(stderr, "irbnav run: fix link: {}\n", err);
      return 1;
    }
    inputs.push_back(std::move(s));
  }
  std::vector<int> fds;
  for (const auto& s : inputs) fds.push_back(s->fd());
  px::FixKey key;
  if (!px::loadFixKeyFile(o.key, key, err)) {
    fmt::print(stderr, "irbnav run: {}\n", err);
    return 1;
  }
  const px::HmacSha256Authenticator auth(key);

  LiveConfig cfg;
  replayMethodFromName(o.method, cfg.replay.method);
  cfg.replay.filter = filterConfig(o.filter);
  cfg.replay.use_float = o.scalar == "float";
  cfg.replay.horizon_us = hal::secondsToDuration(o.horizon_s);
  cfg.replay.loop.budget_replay_steps = o.budget_steps;
  cfg.prefer_increments = o.src.increments;
  cfg.range_margin = o.limits.range_margin;
  cfg.replay.fix_limits = fixLimits(o.limits);
  cfg.ingest.limits = cfg.replay.fix_limits;
  cfg.ingest.clock = o.sender_clock == "fixed" ? fl::SenderClock::kFixed : fl::SenderClock::kEstimate;
  cfg.ingest.clock_offset_us = hal::secondsToDuration(o.clock_offset_s);

  RunOutputs out;
  if (!o.solution_to.empty()) {
    px::DatagramEndpoint to;
    if (!px::parseDatagramEndpoint(o.solution_to, to, err) || !out.stream.connect(to, err)) {
      fmt::print(stderr, "irbnav run: solution stream: {}\n", err);
      return 1;
    }
    out.streaming = true;
    out.format = o.solution_format;
    if (o.solution_format == "nmea") out.origin = {o.nmea_origin[0], o.nmea_origin[1], o.nmea_origin[2]};
  }
  out.max_rejected_recorded = o.record_max_rejected;
  if (!o.record.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.record, ec);
    const std::string d = o.record + "/";
    if (ec || !out.solution.open(d + "solution.csv", err) || !out.fixes.open(d + "fixes.csv", err) ||
        !out.datagrams.open(d + "datagrams.csv", err)) {
      fmt::print(stderr, "irbnav run: --record {}: {}\n", o.record, ec ? ec.message() : err);
      return 1;
    }
    writeHeader(out.solution,
                fmt::format("irbnav {} run: the live solution, one row per IMU sample; times: seconds on the IMU's "
                            "time base ({})",
                            IRBNAV_VERSION,
                            !o.src.port.empty() ? "the GX3-35's internal timestamp, unwrapped, 0 at the first AHRS packet"
                                                : "the recording's or the phone's own"),
                kTrajectoryHeader);
    writeHeader(out.fixes,
                "the fixes as delivered to the navigator, on the IMU's time base, exact (replay: session.txt)",
                kFixesHeader);
    writeHeader(out.datagrams, "every fix datagram as received: arrival on the rig's monotonic clock, verdict",
                "t_rx_mono_s,verdict,length,hex");
  }

  LiveSourceOptions so = o.src;
  so.record_dir = o.record;
  so.allow_remote = o.allow_remote;
  so.range_margin = o.limits.range_margin;
  std::unique_ptr<LiveSource> source = makeLiveSource(so, err);
  if (source == nullptr) {
    fmt::print(stderr, "irbnav run: {}\n", err);
    return 2;
  }
  LiveNavigator live(cfg, auth, out);
  if (!source->start(live)) return 1;

  px::installInterruptHandler();
  px::tightenTimerSlack();
  if (o.realtime > 0 && !px::enterRealtime(o.realtime, err)) {
    fmt::print(stderr, "irbnav run: --realtime: {}\n", err);
    return 1;
  }
  const bool tty = px::stderrIsTerminal();
  const hal::DurationUs period = static_cast<hal::DurationUs>(1e6 / o.loop_hz + 0.5);
  const hal::DurationUs solution_period = static_cast<hal::DurationUs>(1e6 / o.solution_hz + 0.5);
  const hal::TimeUs t0 = hal::monotonicNow();
  const hal::TimeUs end = o.duration_s > 0 ? t0 + hal::secondsToDuration(o.duration_s) : INT64_MAX;
  DurationHistogram lateness, work, fix_latency;
  std::uint64_t seq = 0;
  core::LoopSchedule schedule(period);  // the ticks' grid, lateness, overruns, skipped ticks
  schedule.start(t0);
  hal::TimeUs next_solution = t0, next_status = t0;
  bool source_ended = false;
  std::uint64_t applied_seen = 0, resolved_seen = 0;
  std::vector<hal::TimeUs> pending_arrivals;  // rig-clock arrivals of delivered fixes not applied yet
  std::array<std::uint8_t, 512> buf{};
  auto fixes_rejected = [&]() { return live.ingest().rejected(); };
  auto status_line = [&](bool final_line) {
    const ReplaySummary s = live.summary();
    const hal::TimeUs now = hal::monotonicNow();
    const double span = hal::durationToSeconds(now - t0);
    const LiveFixCounters& fc = live.fixCounters();
    const std::string age = live.latest().fix_age_s >= 0 ? fmt::format("{:.1f} s", live.latest().fix_age_s) : "-";
    const std::string r95 = live.latest().position_valid && live.latest().r95_m >= 0
                                ? fmt::format("  r95 {:.2f} m", live.latest().r95_m)
                                : std::string();
    const std::string line = fmt::format(
        "{:7.1f} s  imu {:.1f} Hz  {}{}  fixes {} applied, {} rejected  last fix {}  late max {} µs  overruns {}  "
        "worst replay {} steps{}",
        span, span > 0 ? static_cast<double>(s.samples) / span : 0.0, live.latest().status, r95, s.applied,
        fixes_rejected() + fc.before_imu + fc.refused_as_read, age, lateness.maxUs(),
        schedule.diagnostics().overruns, s.replay_steps_max,
        source->reconnects() ? fmt::format("  {} reconnects", source->reconnects()) : std::string());
    if (tty && !final_line) {
      fmt::print(stderr, "\r{}\033[K", line);
    } else {
      fmt::print(stderr, "{}{}\n", tty ? "\r" : "", line);
    }
  };
  while (!px::interruptRequested() && hal::monotonicNow() < end && !source_ended) {
    // Until the tick: fix datagrams, stamped as they arrive.
    for (;;) {
      const hal::TimeUs now = hal::monotonicNow();
      if (schedule.due(now) || px::interruptRequested()) break;
      const int ready = fds.empty() ? -1 : px::waitReadable(fds, schedule.untilNextUs(now));
      if (fds.empty()) std::this_thread::sleep_for(std::chrono::microseconds(schedule.untilNextUs(now)));
      if (ready < 0) continue;
      for (int k = 0; k < 64; ++k) {  // drain, bounded: a flood cannot stall the loop
        const px::DatagramReceive r = inputs[static_cast<std::size_t>(ready)]->receive(buf);
        if (r.status != px::DatagramReceive::Status::kDatagram) break;
        const hal::TimeUs t_rx = hal::monotonicNow();
        const std::size_t kept = r.truncated ? buf.size() : r.length;
        const std::uint64_t before = live.fixCounters().delivered;
        live.onFixDatagram(std::span<const std::uint8_t>(buf.data(), kept), r.length, t_rx);
        if (live.fixCounters().delivered != before) pending_arrivals.push_back(t_rx);
      }
    }
    const hal::TimeUs tick_start = hal::monotonicNow();
    lateness.add(schedule.beginTick(tick_start));
    // The samples: everything that arrived (or is due) since the last tick.
    source_ended = !source->poll(live, tick_start);
    // A fix applied: the corrected solution leaves at once. Fixes leave the pipeline in arrival order (the
    // queue is FIFO): each one resolved (applied or refused) takes its arrival off the pending list.
    const ReplaySummary s = live.summary();
    const bool corrected = s.applied != applied_seen;
    std::uint64_t resolved = s.applied + s.nav_too_old + s.nav_duplicate;
    for (std::size_t v = 1; v < s.queue_verdicts.size(); ++v) resolved += s.queue_verdicts[v];
    if (resolved != resolved_seen) {
      const hal::TimeUs now = hal::monotonicNow();
      const std::uint64_t newly = resolved - resolved_seen;
      const std::uint64_t applied = s.applied - applied_seen;
      for (std::uint64_t k = 0; k < newly && !pending_arrivals.empty(); ++k) {
        if (k + applied >= newly) fix_latency.add(now - pending_arrivals.front());  // the newest are the applied
        pending_arrivals.erase(pending_arrivals.begin());
      }
      resolved_seen = resolved;
      applied_seen = s.applied;
    }
    if ((corrected || tick_start >= next_solution) && live.haveImu()) {
      SolutionMessage m;
      m.seq = seq++;
      m.row = live.latest();
      m.t_mono_us = live.latestHostUs();
      m.fixes_applied = s.applied;
      m.fixes_rejected = fixes_rejected();
      m.corrected = corrected;
      out.publish(m);
      if (tick_start >= next_solution) next_solution += solution_period;
      if (next_solution < tick_start) next_solution = tick_start + solution_period;
    }
    if (!o.quiet && tick_start >= next_status) {
      status_line(false);
      next_status = tick_start + (tty ? 250'000 : 5'000'000);
    }
    work.add(schedule.endTick(hal::monotonicNow()));  // behind by over a tick: skipped, never burst
  }
  // The stop: everything read is navigated, every file closed, the summary printed.
  bool ok = true;
  if (!source->finish(live, err)) {
    fmt::print(stderr, "irbnav run: {}\n", err);
    ok = false;
  }
  if (!o.quiet) status_line(true);
  if (out.datagrams.isOpen() && out.rejected_not_recorded != 0) {
    out.datagrams.line(fmt::format("# {} more rejected datagrams not recorded (at most {} are; their verdicts are "
                                   "counted in the run's summary)",
                                   out.rejected_not_recorded, out.max_rejected_recorded));
  }
  for (TextWriter* w : {&out.solution, &out.fixes, &out.datagrams}) {
    if (w->isOpen() && !w->close(err)) {
      fmt::print(stderr, "irbnav run: {}\n", err);
      ok = false;
    }
  }
  const ReplaySummary s = live.summary();
  const double wall_s = hal::durationToSeconds(hal::monotonicNow() - t0);
  fmt::print("irbnav run: {}, method {}, {:.1f} s{}\n", source->describe(), o.method, wall_s,
             px::interruptRequested() ? ", stopped by the user" : (source_ended ? ", the recording ended" : ""));
  if (!source->report().empty()) fmt::print("  {}\n", source->report());
  for (const std::string& line : summaryLines(s, 0.0)) fmt::print("  {}\n", line);
  std::string verdicts;
  for (int v = 0; v < static_cast<int>(fl::IngestVerdict::kCount); ++v) {
    const std::uint64_t n = live.ingest().count(static_cast<fl::IngestVerdict>(v));
    if (n != 0) verdicts += fmt::format("{}{} {}", verdicts.empty() ? "" : ", ", n, fl::ingestVerdictName(static_cast<fl::IngestVerdict>(v)));
  }
  const LiveFixCounters& fc = live.fixCounters();
  fmt::print("  fix link: {} datagrams: {}; {} before the IMU, {} refused by the fix rules, {} arrivals moved after "
             "the newest sample\n",
             live.ingest().received(), verdicts.empty() ? "none" : verdicts, fc.before_imu, fc.refused_as_read,
             fc.arrival_moved);
  if (out.rejected_not_recorded != 0) {
    fmt::print("  record: {} rejected datagrams beyond the first {} counted, not recorded (a flood)\n",
               out.rejected_not_recorded, out.max_rejected_recorded);
  }
  const fl::ClockOffsetEstimator& ce = live.ingest().estimator();
  if (cfg.ingest.clock == fl::SenderClock::kEstimate && ce.valid()) {
    fmt::print("  sender clock: rig = sender {:+.6f} s, skew {:+.1f} ppm, {} steps\n",
               static_cast<double>(ce.offset()) * 1e-6, ce.skewPpm(), ce.steps());
  }
  fmt::print("  loop at {:.0f} Hz: lateness {}; work {}; {} overruns, {} ticks skipped\n", o.loop_hz, lateness.text(),
             work.text(), schedule.diagnostics().overruns, schedule.diagnostics().skipped_ticks);
  if (fix_latency.count() != 0) fmt::print("  fix arrival to corrected solution: {}\n", fix_latency.text());
  if (out.streaming) fmt::print("  solution stream: {} messages to {} ({} not delivered)\n", out.sent, o.solution_to, out.send_errors);
  fmt::print("  CPU {:.3f} s ({:.1f} % of one core), peak memory {:.1f} MiB\n", px::cpuSeconds(),
             wall_s > 0 ? 100.0 * px::cpuSeconds() / wall_s : 0.0,
             static_cast<double>(px::peakResidentBytes()) / (1024.0 * 1024.0));
  if (!o.record.empty()) {
    const std::string text = fmt::format("# irbnav {} run, recorded\nreplay: (cd {} && {})\n", IRBNAV_VERSION,
                                         o.record, replayCommand(o, *source));
    if (!writeTextFile(o.record + "/session.txt", text, err)) {
      fmt::print(stderr, "irbnav run: {}\n", err);
      ok = false;
    }
    fmt::print("  record: {} (replay it: see session.txt)\n", o.record);
  }
  return ok ? 0 : 1;
}

}  // namespace

CommandAction addRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Navigate live: a GX3-35, fixes from the fix link, the solution published (docs/live.md)");
  CLI::Option* port =
      addStreamingPortOptions(cmd, o->src.port, o->src.baud, o->src.rate_hz, "The GX3-35's serial port (/dev/ttyACM0, ...)", false);
  CLI::Option* imu = cmd->add_option("--imu", o->src.imu,
                                     "Instead of --port: a phone recording or irbnav IMU CSV, released in real time "
                                     "(the phone stand-in; Sensor Logger: its accelerometer and gyroscope files)")
                         ->expected(1, 2)
                         ->excludes(port);
  CLI::Option* phone = cmd->add_option("--phone-listen", o->src.phone_listen,
                                       "Instead of --port: a phone streaming its app's text lines (header first) "
                                       "to this UDP endpoint (loopback unless --allow-remote)")
                           ->excludes(port)
                           ->excludes(imu);
  port->excludes(imu);
  port->excludes(phone);
  imu->excludes(phone);
  cmd->add_option("--format", o->src.imu_format, "With --imu or --phone-listen: the format (auto: from the header)")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  addStreamLagOptions(cmd, o->src.accel_lag_us, o->src.gyro_lag_us);
  cmd->add_flag("--increments", o->src.increments, "Stream and integrate Δθ/Δv instead of accel/gyro");
  cmd->add_option("--key", o->key, "The fix link's pre-shared key: a file of hex digits, mode 0600 (docs/formats.md)")
      ->required();
  cmd->add_option("--fix-listen", o->fix_listen, "UDP endpoint the fixes arrive on (loopback unless --allow-remote); empty: none")
      ->capture_default_str();
  cmd->add_option("--fix-socket", o->fix_socket, "Also a Unix datagram socket for fixes: unix:PATH (mode 0600)");
  cmd->add_flag("--allow-remote", o->allow_remote, "Allow --fix-listen and --phone-listen on a non-loopback address");
  cmd->add_option("--sender-clock", o->sender_clock, "estimate: the sender clock's offset from the send times; fixed: --clock-offset-s")
      ->check(CLI::IsMember({"estimate", "fixed"}))
      ->capture_default_str();
  cmd->add_option("--clock-offset-s", o->clock_offset_s, "With --sender-clock fixed: rig clock = sender clock + this, s")
      ->capture_default_str();
  cmd->add_option("--method", o->method, "dabove: the paper's method; eskf: the error-state filter; eskf-ped: with pedestrian constraints")
      ->check(CLI::IsMember({"dabove", "eskf", "eskf-ped"}))
      ->capture_default_str();
  addFilterOptions(cmd, o->filter);
  cmd->add_option("--scalar", o->scalar, "The core's scalar")->check(CLI::IsMember({"double", "float"}))->capture_default_str();
  cmd->add_option("--horizon-s", o->horizon_s, "Longest fix latency accepted, s")->check(finiteRange(0.1, 600.0))->capture_default_str();
  cmd->add_option("--budget-steps", o->budget_steps, "Strapdown steps one loop step may spend on a replay")
      ->check(finiteRange(std::uint64_t{1}, std::uint64_t{100'000'000}))
      ->capture_default_str();
  cmd->add_option("--loop-hz", o->loop_hz, "The loop's tick rate on the monotonic clock, Hz")
      ->check(finiteRange(1.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--solution-to", o->solution_to, "Publish the solution as JSON lines to this UDP endpoint (docs/formats.md)");
  cmd->add_option("--solution-format", o->solution_format,
                  "json: JSON lines; binary: 96-byte IRBS records; nmea: GGA and HDT sentences (docs/formats.md)")
      ->check(CLI::IsMember({"json", "binary", "nmea"}))
      ->capture_default_str();
  cmd->add_option("--nmea-origin", o->nmea_origin, "With nmea: the ENU frame's origin, LAT,LON,H (degrees, degrees, m)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--solution-rate", o->solution_hz, "Solutions a second on the stream (and one at once after each applied fix)")
      ->check(finiteRange(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--record", o->record, "Record the run into this folder: capture, fixes as delivered, datagrams, solution");
  addPlausibilityOptions(cmd, o->limits);
  cmd->add_option("--record-max-rejected", o->record_max_rejected,
                  "Rejected fix datagrams kept in the record; beyond, counted only (a flood cannot fill the disk)")
      ->check(finiteRange(std::uint64_t{0}, std::uint64_t{100'000'000}))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Seconds to run (default: until Ctrl-C or SIGTERM)")->check(finiteRange(0.0, 1e7));
  cmd->add_flag("--quiet", o->quiet, "No status line");
  cmd->add_option("--realtime", o->realtime, "Run the loop SCHED_FIFO at this priority with memory locked (needs CAP_SYS_NICE)")
      ->check(finiteRange(1, 99));
  cmd->footer("One of --port, --phone-listen and --imu is required. Ctrl-C or SIGTERM stops cleanly: what was read is navigated, the record closed, the summary printed.\n"
              "Exit codes: 0 stopped by duration or signal; 1 a port, device, key, socket or file error; 2 bad usage.");
  return [o]() { return runLive(*o); };
}

}  // namespace irbnav::tools
