// `irbnav listen`: a listener of the solution stream (docs/formats.md, "Solution stream"), from `irbnav run`'s
// datagrams or the firmware's UART2 (COBS-framed solution and status records): counts what arrives and what
// was lost, writes it to a CSV, and with a truth measures the live error (the whole-rig bench tests' check,
// docs/live.md and docs/firmware.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/platform/posix/serial_port.hpp"
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"
#include "irbnav/drivers/fixlink/input_record.hpp"
#include "irbnav/drivers/fixlink/status_record.hpp"
#include "irbnav/tools/nav_files.hpp"
#include "irbnav/tools/solution_stream.hpp"

namespace irbnav::tools {

namespace {

namespace px = platform::posix;

struct ListenOptions {
  std::string from = "127.0.0.1:5601";
  bool allow_remote = false;
  double duration_s = 0.0;
  std::string truth;
  std::int64_t t0_mono_us = INT64_MIN;
  double settle_s = 5.0;
  double max_error_m = 0.0;
  double max_p95_m = 0.0;
  std::string out;
  bool print = false;
  std::uint32_t baud = 115200;
  std::string inputs_out;
};

// One message's numbers, or false (counted as malformed) when a field is missing or not a number.
bool readMessage(const nlohmann::json& j, std::uint64_t& seq, std::int64_t& t_mono_us, bool& valid,
                 Eigen::Vector3d& p, bool& corrected) {
  if (!j.is_object() || !j.contains("seq") || !j["seq"].is_number_unsigned() || !j.contains("t_mono_us") ||
      !j["t_mono_us"].is_number_integer() || !j.contains("valid") || !j["valid"].is_boolean()) {
    return false;
  }
  seq = j["seq"].get<std::uint64_t>();
  t_mono_us = j["t_mono_us"].get<std::int64_t>();
  valid = j["valid"].get<bool>();
  corrected = j.contains("corrected") && j["corrected"].is_boolean() && j["corrected"].get<bool>();
  if (!valid) return true;
  const nlohmann::json& a = j["p_enu_m"];
  if (!a.is_array() || a.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!a[static_cast<std::size_t>(i)].is_number()) return false;
    p(i) = a[static_cast<std::size_t>(i)].get<double>();
  }
  return true;
}

// What a listener has received: every message judged once (onMessage), the counts, the 2D errors against a
// truth. A solution's t_mono_us is on the sender's clock: the rig's CLOCK_MONOTONIC for `irbnav run`'s
// datagrams (the same as this machine's), the board's clock for the firmware's serial line, which the status
// records map onto this machine's (each record's making time against its arrival: the smallest difference,
// the line's delay at its shortest; docs/live.md, "The firmware's solution stream").
class ListenSession {
 public:
  ListenSession(const ListenOptions& o, const std::vector<ReferencePose>& truth, TextWriter& out, bool board_clock)
      : o_(o), truth_(truth), out_(out), board_clock_(board_clock) {}
  // The recording firmware's input records go, with exact decimals, to these (open) writers.
  void recordInputs(TextWriter* imu, TextWriter* fixes) {
    imu_out_ = imu;
    fixes_out_ = fixes;
  }

  // One message (a datagram, or a serial frame) that arrived at t_rx_us (this machine's monotonic clock).
  // False when writing failed (said on standard error).
  bool onMessage(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_us) {
    ++received_;
    drivers::fixlink::StatusRecord status;
    if (drivers::fixlink::decodeStatusRecord(bytes, status)) {
      ++statuses_;
      last_status_ = status;
      const hal::DurationUs offset = t_rx_us - status.t_mono_us;
      if (!have_offset_ || offset < offset_us_) offset_us_ = offset;
      have_offset_ = true;
      return true;
    }
    if (onInput(bytes)) return true;
    std::uint64_t seq = 0;
    std::int64_t t_mono = 0;
    bool valid = false, corrected = false;
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "IRBS", 4) == 0;
    if (binary) {
      SolutionMessage m;
      if (!decodeSolutionBinary(bytes, m)) return malformed();
      ++binary_;
      seq = m.seq;
      t_mono = m.t_mono_us;
      valid = m.row.position_valid;
      p = m.row.p_n_m;
      corrected = m.corrected;
    } else if (!bytes.empty() && bytes[0] == '$') {  // NMEA: counted, not measured (no sequence, no time base)
      ++nmea_;
      return !o_.print || writeStdout(bytes);
    } else {
      const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
      if (j.is_discarded() || !readMessage(j, seq, t_mono, valid, p, corrected)) return malformed();
    }
    if (valid && !p.allFinite()) return malformed();  // a JSON number beyond a double's range reads as infinite
    if (have_seq_ && seq > next_seq_) lost_ += seq - next_seq_;
    if (have_seq_ && seq < next_seq_) ++reordered_;
    if (!have_seq_ || seq >= next_seq_) next_seq_ = seq + 1;
    have_seq_ = true;
    valid_ += valid ? 1u : 0u;
    corrected_ += corrected ? 1u : 0u;
    const double e2d = valid ? measure(t_mono, p) : -1.0;
    if (o_.print && !binary && !writeStdout(bytes)) return false;  // JSON lines as text
    if (out_.isOpen()) {
      out_.line(fmt::format("{:.6f},{},{},{},{},{},{},{}", static_cast<double>(t_mono) * 1e-6, seq, valid ? 1 : 0,
                            valid ? fmt::format("{:.6f}", p.x()) : "", valid ? fmt::format("{:.6f}", p.y()) : "",
                            valid ? fmt::format("{:.6f}", p.z()) : "", corrected ? 1 : 0,
                            e2d >= 0 ? fmt::format("{:.6f}", e2d) : ""));
    }
    return true;
  }
  void onLineError() { ++malformed_; }  // a serial frame the framing dropped (cut short or too long)
  void onTruncated() { ++truncated_; }  // a datagram longer than the receive buffer

  // The summary on standard output, the bounds judged: the exit code.
  int finish() const;

 private:
  // An input record (drivers/fixlink/input_record.hpp), written out when asked for: true when it was one.
  bool onInput(std::span<const std::uint8_t> bytes) {
    hal::ImuSample sample;
    hal::AbsoluteFix fix;
    if (drivers::fixlink::decodeImuRecord(bytes, sample)) {
      ++imu_inputs_;
      if (imu_out_ != nullptr && sample.kind == hal::ImuKind::kRate) imu_out_->line(formatImuRowExact(sample));
      return true;
    }
    if (drivers::fixlink::decodeFixRecord(bytes, fix)) {
      ++fix_inputs_;
      if (fixes_out_ != nullptr) fixes_out_->line(formatFixRow(fix, FixPrecision::kExact));
      return true;
    }
    return false;
  }

  bool malformed() {
    ++malformed_;
    return true;
  }
  static bool writeStdout(std::span<const std::uint8_t> bytes) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) == bytes.size() && !std::ferror(stdout)) return true;
    fmt::print(stderr, "irbnav listen: standard output: writing failed (disk full or output closed)\n");
    return false;
  }
  // The 2D error of a valid solution against the truth, or -1 (no truth, outside it, the clock not yet known).
  double measure(std::int64_t t_mono, const Eigen::Vector3d& p) {
    if (truth_.empty()) return -1.0;
    if (board_clock_ && !have_offset_) {
      ++before_clock_;
      return -1.0;
    }
    ReferencePose ref;
    const hal::TimeUs t_walk = t_mono + (board_clock_ ? offset_us_ : 0) - o_.t0_mono_us;
    if (!interpolateReference(truth_, t_walk, ref, &hint_)) {
      ++outside_truth_;
      return -1.0;
    }
    const double e2d = (p - ref.p_n_m).head<2>().norm();
    if (t_walk >= hal::secondsToDuration(o_.settle_s)) errors_.push_back(e2d);
    return e2d;
  }

  const ListenOptions& o_;
  const std::vector<ReferencePose>& truth_;
  TextWriter& out_;
  bool board_clock_;
  std::uint64_t received_ = 0, malformed_ = 0, valid_ = 0, corrected_ = 0, lost_ = 0, reordered_ = 0;
  std::uint64_t outside_truth_ = 0, before_clock_ = 0, binary_ = 0, nmea_ = 0, statuses_ = 0;
  std::uint64_t imu_inputs_ = 0, fix_inputs_ = 0;
  TextWriter* imu_out_ = nullptr;
  TextWriter* fixes_out_ = nullptr;
  bool have_seq_ = false, have_offset_ = false;
  std::uint64_t next_seq_ = 0;
  hal::DurationUs offset_us_ = 0;
  drivers::fixlink::StatusRecord last_status_{};
  std::vector<double> errors_;
  std::size_t hint_ = 0;
  std::uint64_t truncated_ = 0;
};

std::string describeStatus(const drivers::fixlink::StatusRecord& s) {
  return fmt::format("{} samples, {} UART0 bytes ({} lost), {} MIP checksum failures, {} MIP bytes skipped; fixes {} "
                     "accepted, {} refused, {} applied; {} ticks, {} overruns, {} skipped, worst lateness {} µs, "
                     "worst work {} µs, worst replay {} steps; {} solution and {} status records dropped; {} IMU "
                     "silences, the longest {} ms; refused by reason: {} bad tag, {} replayed, {} bad length, {} bad "
                     "format, {} implausible, {} capture out of bounds, {} rate limited; {} fix frames dropped",
                     s.samples, s.uart_rx_bytes, s.uart_rx_lost, s.mip_checksum_failures, s.mip_bytes_skipped,
                     s.fixes_accepted, s.fixes_refused, s.fixes_applied, s.ticks, s.overruns, s.skipped_ticks,
                     s.worst_lateness_us, s.worst_work_us, s.worst_replay_steps, s.solutions_dropped,
                     s.statuses_dropped, s.imu_silences, s.longest_silence_ms, s.refused_bad_tag, s.refused_replayed,
                     s.refused_bad_length, s.refused_bad_format, s.refused_implausible, s.refused_out_of_bounds,
                     s.refused_rate_limited, s.fix_frames_dropped);
}

int ListenSession::finish() const {
  fmt::print("irbnav listen: {} messages on {} ({} binary, {} NMEA, {} status records): {} valid, {} sent at once "
             "after a fix; {} lost, {} out of order, {} malformed, {} too long\n",
             received_, o_.from, binary_, nmea_, statuses_, valid_, corrected_, lost_, reordered_, malformed_,
             truncated_);
  if (imu_inputs_ + fix_inputs_ > 0) {
    fmt::print("  input records (the recording firmware's): {} samples, {} fixes{}\n", imu_inputs_, fix_inputs_,
               o_.inputs_out.empty() ? "" : fmt::format(", written to {}/imu.csv and fixes.csv", o_.inputs_out));
  }
  if (statuses_ > 0) {
    fmt::print("  the last status record (the rig's clock {} µs; {} µs behind this machine's): {}\n",
               last_status_.t_mono_us, offset_us_, describeStatus(last_status_));
  }
  if (truth_.empty()) return received_ == 0 ? 1 : 0;
  if (errors_.empty()) {
    fmt::print(stderr, "irbnav listen: no valid solution within the truth after the first {} s{}\n", o_.settle_s,
               board_clock_ && !have_offset_ ? " (no status record came, which maps the rig's clock)" : "");
    return 1;
  }
  std::vector<double> sorted = errors_;
  std::sort(sorted.begin(), sorted.end());
  double sq = 0.0, sum = 0.0;
  for (double e : errors_) {
    sq += e * e;
    sum += e;
  }
  const double n = static_cast<double>(errors_.size());
  const double p95 = sorted[static_cast<std::size_t>(0.95 * (n - 1))];
  const double worst = sorted.back();
  fmt::print("  2D error against the truth (after {} s): mean {:.3f} m, rms {:.3f} m, p95 {:.3f} m, max {:.3f} m "
             "(n {}; {} outside the truth's span, {} before the rig's clock was known)\n",
             o_.settle_s, sum / n, std::sqrt(sq / n), p95, worst, errors_.size(), outside_truth_, before_clock_);
  bool ok = true;
  if (o_.max_error_m > 0 && worst > o_.max_error_m) {
    fmt::print(stderr, "irbnav listen: the worst 2D error {:.3f} m exceeds --max-error-m {}\n", worst, o_.max_error_m);
    ok = false;
  }
  if (o_.max_p95_m > 0 && p95 > o_.max_p95_m) {
    fmt::print(stderr, "irbnav listen: the 95th percentile {:.3f} m exceeds --max-p95-m {}\n", p95, o_.max_p95_m);
    ok = false;
  }
  return ok ? 0 : 1;
}

// Datagrams from a UDP or Unix socket until the end or Ctrl-C; false on a socket or write error.
bool listenDatagrams(const ListenOptions& o, hal::TimeUs t_end, ListenSession& session) {
  std::string err;
  px::DatagramEndpoint at;
  px::DatagramSocket sock;
  if (!px::parseDatagramEndpoint(o.from, at, err) || !sock.bind(at, o.allow_remote, err)) {
    fmt::print(stderr, "irbnav listen: {}\n", err);
    return false;
  }
  std::array<std::uint8_t, 4096> buf{};
  const int fds[] = {sock.fd()};
  while (!px::interruptRequested() && hal::monotonicNow() < t_end) {
    const hal::TimeUs left = std::min<hal::TimeUs>(t_end - hal::monotonicNow(), 100'000);
    if (px::waitReadable(fds, left) < 0) continue;
    for (;;) {
      const px::DatagramReceive r = sock.receive(buf);
      if (r.status != px::DatagramReceive::Status::kDatagram) break;
      if (r.truncated) {
        session.onTruncated();
        continue;
      }
      if (!session.onMessage(std::span<const std::uint8_t>(buf.data(), r.length), hal::monotonicNow())) return false;
    }
  }
  return true;
}

// COBS frames from a serial line (the firmware's UART2: docs/formats.md, "Fix frames on a serial line" frames
// them the same way) until the end or Ctrl-C; false when the port fails or writing fails.
bool listenSerial(const ListenOptions& o, const std::string& path, hal::TimeUs t_end, ListenSession& session) {
  px::SerialPort port;
  if (!port.open(path, o.baud)) {
    fmt::print(stderr, "irbnav listen: {}\n", port.error());
    return false;
  }
  drivers::fixlink::BasicCobsFrameDecoder<std::max(drivers::fixlink::kSolutionRecordBytes,
                                                   drivers::fixlink::kStatusRecordBytes)>
      frames;
  std::array<std::uint8_t, 1024> buf{};
  while (!px::interruptRequested() && hal::monotonicNow() < t_end) {
    const hal::TimeUs left = std::min<hal::TimeUs>(t_end - hal::monotonicNow(), 100'000);
    const hal::ReadResult r = port.read(buf, left);
    if (r.status == hal::Status::kDisconnected || r.status == hal::Status::kIoError) {
      fmt::print(stderr, "irbnav listen: {}: {}\n", path, port.error());
      return false;
    }
    for (std::size_t i = 0; i < r.count; ++i) {
      const drivers::fixlink::FrameEvent e = frames.push(buf[i]);
      if (e == drivers::fixlink::FrameEvent::kFrame && !session.onMessage(frames.frame(), r.t_rx_us)) return false;
      if (e == drivers::fixlink::FrameEvent::kOversize || e == drivers::fixlink::FrameEvent::kMalformed) {
        session.onLineError();
      }
    }
  }
  return true;
}

int runListen(const ListenOptions& o) {
  std::string err;
  std::vector<ReferencePose> truth;
  if (!o.truth.empty()) {
    if (o.t0_mono_us == INT64_MIN) {
      fmt::print(stderr, "irbnav listen: --truth needs --t0-mono-us (the truth's t = 0 on CLOCK_MONOTONIC)\n");
      return 2;
    }
    if (!hal::isPlausibleTime(o.t0_mono_us)) {
      fmt::print(stderr, "irbnav listen: --t0-mono-us {}: beyond ±2^52 µs, no clock's time\n", o.t0_mono_us);
      return 2;
    }
    if (!readReference(o.truth, truth, err)) {
      fmt::print(stderr, "irbnav listen: {}\n", err);
      return 1;
    }
  }
  TextWriter out;
  if (!o.out.empty()) {
    if (!out.open(o.out, err)) {
      fmt::print(stderr, "irbnav listen: {}\n", err);
      return 1;
    }
    writeHeader(out, "irbnav listen: the solution stream as received", "t_mono_s,seq,valid,e_m,n_m,u_m,corrected,error_2d_m");
  }
  const std::string serial_prefix = "serial:";
  const bool serial = o.from.rfind(serial_prefix, 0) == 0;
  ListenSession session(o, truth, out, serial);
  TextWriter imu_out, fixes_out;
  if (!o.inputs_out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.inputs_out, ec);
    if (ec || !imu_out.open(o.inputs_out + "/imu.csv", err) || !fixes_out.open(o.inputs_out + "/fixes.csv", err)) {
      fmt::print(stderr, "irbnav listen: {}\n", ec ? fmt::format("{}: {}", o.inputs_out, ec.message()) : err);
      return 1;
    }
    const std::string comment = "irbnav listen: the rig's inputs as it navigated them, on its board clock";
    writeHeader(imu_out, comment, kImuCsvHeader);
    writeHeader(fixes_out, comment, kFixesHeader);
    session.recordInputs(&imu_out, &fixes_out);
  }
  px::installInterruptHandler();
  const hal::TimeUs t_end = o.duration_s > 0 ? hal::monotonicNow() + hal::secondsToDuration(o.duration_s) : INT64_MAX;
  const bool ok = serial ? listenSerial(o, o.from.substr(serial_prefix.size()), t_end, session)
                         : listenDatagrams(o, t_end, session);
  if (!ok) return 1;
  for (TextWriter* w : {&out, &imu_out, &fixes_out}) {
    if (w->isOpen() && !w->close(err)) {
      fmt::print(stderr, "irbnav listen: {}\n", err);
      return 1;
    }
  }
  return session.finish();
}

}  // namespace

CommandAction addListenCommand(CLI::App& app) {
  auto o = std::make_shared<ListenOptions>();
  CLI::App* cmd = app.add_subcommand("listen", "Receive the solution stream of `irbnav run`; with a truth, measure its error");
  cmd->add_option("--from", o->from,
                  "Where the stream comes from: a UDP endpoint (HOST:PORT), unix:PATH, or serial:PATH (the firmware's "
                  "UART2: COBS-framed solution and status records, its clock mapped by the status records)")
      ->capture_default_str();
  cmd->add_option("--baud", o->baud, "serial: the line's rate, baud")
      ->check(CLI::Range(1200u, 4'000'000u))
      ->capture_default_str();
  cmd->add_flag("--allow-remote", o->allow_remote, "Allow a non-loopback address");
  cmd->add_option("--duration", o->duration_s, "Seconds to listen (default: until Ctrl-C)")->check(finiteRange(0.0, 1e7));
  cmd->add_option("--truth", o->truth, "A reference trajectory to compare with (docs/formats.md)");
  cmd->add_option("--t0-mono-us", o->t0_mono_us, "CLOCK_MONOTONIC µs at the truth's t = 0 (irbnav emulate --origin-out)");
  cmd->add_option("--settle-s", o->settle_s, "Leave the first seconds of the truth out of the error figures")
      ->capture_default_str();
  cmd->add_option("--max-error-m", o->max_error_m, "Fail (exit 1) when a 2D error exceeds this, m");
  cmd->add_option("--max-p95-m", o->max_p95_m, "Fail (exit 1) when the 95th percentile 2D error exceeds this, m");
  cmd->add_option("--out", o->out, "Write every message received to this CSV");
  cmd->add_flag("--print", o->print, "Print each message (JSON lines) to standard output");
  cmd->add_option("--inputs-out", o->inputs_out,
                  "serial: write the recording firmware's input records to DIR/imu.csv and DIR/fixes.csv (exact "
                  "decimals, the board clock: `irbnav replay` takes them)");
  cmd->footer("Exit codes: 0 done (and within the bounds); 1 nothing received, a bound exceeded, a file or socket error; "
              "2 bad usage.");
  return [o]() { return runListen(*o); };
}

}  // namespace irbnav::tools
