// `irbnav listen`: a listener of the solution stream (docs/formats.md, "Solution stream"): counts what
// arrives and what was lost, writes it to a CSV, and with a truth measures the live error (the whole-rig
// bench test's check, docs/live.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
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

int runListen(const ListenOptions& o) {
  std::string err;
  std::vector<ReferencePose> truth;
  if (!o.truth.empty()) {
    if (o.t0_mono_us == INT64_MIN) {
      fmt::print(stderr, "irbnav listen: --truth needs --t0-mono-us (the truth's t = 0 on CLOCK_MONOTONIC)\n");
      return 2;
    }
    if (!readReference(o.truth, truth, err)) {
      fmt::print(stderr, "irbnav listen: {}\n", err);
      return 1;
    }
  }
  px::DatagramEndpoint at;
  px::DatagramSocket sock;
  if (!px::parseDatagramEndpoint(o.from, at, err) || !sock.bind(at, o.allow_remote, err)) {
    fmt::print(stderr, "irbnav listen: {}\n", err);
    return 1;
  }
  TextWriter out;
  if (!o.out.empty()) {
    if (!out.open(o.out, err)) {
      fmt::print(stderr, "irbnav listen: {}\n", err);
      return 1;
    }
    writeHeader(out, "irbnav listen: the solution stream as received", "t_mono_s,seq,valid,e_m,n_m,u_m,corrected,error_2d_m");
  }
  px::installInterruptHandler();
  const hal::TimeUs t_end = o.duration_s > 0 ? hal::monotonicNow() + hal::secondsToDuration(o.duration_s) : INT64_MAX;
  std::array<std::uint8_t, 4096> buf{};
  std::uint64_t received = 0, malformed = 0, truncated = 0, valid_n = 0, corrected_n = 0, lost = 0, reordered = 0;
  std::uint64_t outside_truth = 0, binary_n = 0, nmea_n = 0;
  bool have_seq = false;
  std::uint64_t next_seq = 0;
  std::vector<double> errors;
  std::size_t hint = 0;
  const int fds[] = {sock.fd()};
  while (!px::interruptRequested() && hal::monotonicNow() < t_end) {
    const hal::TimeUs left = std::min<hal::TimeUs>(t_end - hal::monotonicNow(), 100'000);
    if (px::waitReadable(fds, left) < 0) continue;
    for (;;) {
      const px::DatagramReceive r = sock.receive(buf);
      if (r.status != px::DatagramReceive::Status::kDatagram) break;
      ++received;
      if (r.truncated) {
        ++truncated;
        continue;
      }
      std::uint64_t seq = 0;
      std::int64_t t_mono = 0;
      bool valid = false, corrected = false;
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      const std::span<const std::uint8_t> bytes(buf.data(), r.length);
      const bool binary = r.length >= 4 && std::memcmp(buf.data(), "IRBS", 4) == 0;
      if (binary) {  // the binary form
        SolutionMessage m;
        if (!decodeSolutionBinary(bytes, m)) {
          ++malformed;
          continue;
        }
        ++binary_n;
        seq = m.seq;
        t_mono = m.t_mono_us;
        valid = m.row.position_valid;
        p = m.row.p_n_m;
        corrected = m.corrected;
      } else if (r.length >= 1 && buf[0] == '$') {  // NMEA: counted, not measured (no sequence, no time base)
        ++nmea_n;
        if (o.print && std::fwrite(buf.data(), 1, r.length, stdout) != r.length) {
          fmt::print(stderr, "irbnav listen: standard output: writing failed (disk full or output closed)\n");
          return 1;
        }
        continue;
      } else {
        const nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end(), nullptr, false);
        if (j.is_discarded() || !readMessage(j, seq, t_mono, valid, p, corrected)) {
          ++malformed;
          continue;
        }
      }
      if (valid && !p.allFinite()) {  // a JSON number beyond a double's range reads as infinite
        ++malformed;
        continue;
      }
      if (have_seq && seq > next_seq) lost += seq - next_seq;
      if (have_seq && seq < next_seq) ++reordered;
      if (!have_seq || seq >= next_seq) next_seq = seq + 1;
      have_seq = true;
      valid_n += valid ? 1u : 0u;
      corrected_n += corrected ? 1u : 0u;
      double e2d = -1.0;
      if (valid && !truth.empty()) {
        ReferencePose ref;
        const hal::TimeUs t_walk = t_mono - o.t0_mono_us;
        if (interpolateReference(truth, t_walk, ref, &hint)) {
          e2d = (p - ref.p_n_m).head<2>().norm();
          if (t_walk >= hal::secondsToDuration(o.settle_s)) errors.push_back(e2d);
        } else {
          ++outside_truth;
        }
      }
      if (o.print && !binary) std::fwrite(buf.data(), 1, r.length, stdout);  // JSON lines as text
      if (o.print && std::ferror(stdout)) {  // a closed pipe (EPIPE) or a full disk: stop, and say so
        fmt::print(stderr, "irbnav listen: standard output: writing failed (disk full or output closed)\n");
        return 1;
      }
      if (out.isOpen()) {
        out.line(fmt::format("{:.6f},{},{},{},{},{},{},{}", static_cast<double>(t_mono) * 1e-6, seq, valid ? 1 : 0,
                             valid ? fmt::format("{:.6f}", p.x()) : "", valid ? fmt::format("{:.6f}", p.y()) : "",
                             valid ? fmt::format("{:.6f}", p.z()) : "", corrected ? 1 : 0,
                             e2d >= 0 ? fmt::format("{:.6f}", e2d) : ""));
      }
    }
  }
  if (out.isOpen() && !out.close(err)) {
    fmt::print(stderr, "irbnav listen: {}\n", err);
    return 1;
  }
  fmt::print("irbnav listen: {} messages on {} ({} binary, {} NMEA): {} valid, {} sent at once after a fix; {} lost, "
             "{} out of order, {} malformed, {} too long\n",
             received, o.from, binary_n, nmea_n, valid_n, corrected_n, lost, reordered, malformed, truncated);
  if (truth.empty()) return received == 0 ? 1 : 0;
  if (errors.empty()) {
    fmt::print(stderr, "irbnav listen: no valid solution within the truth after the first {} s\n", o.settle_s);
    return 1;
  }
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  double sq = 0.0;
  for (double e : errors) sq += e * e;
  const double p95 = sorted[static_cast<std::size_t>(0.95 * static_cast<double>(sorted.size() - 1))];
  const double worst = sorted.back();
  fmt::print("  2D error against the truth (after {} s): mean {:.3f} m, rms {:.3f} m, p95 {:.3f} m, max {:.3f} m "
             "(n {}; {} outside the truth's span)\n",
             o.settle_s, [&] { double s = 0; for (double e : errors) s += e; return s / static_cast<double>(errors.size()); }(),
             std::sqrt(sq / static_cast<double>(errors.size())), p95, worst, errors.size(), outside_truth);
  bool ok = true;
  if (o.max_error_m > 0 && worst > o.max_error_m) {
    fmt::print(stderr, "irbnav listen: the worst 2D error {:.3f} m exceeds --max-error-m {}\n", worst, o.max_error_m);
    ok = false;
  }
  if (o.max_p95_m > 0 && p95 > o.max_p95_m) {
    fmt::print(stderr, "irbnav listen: the 95th percentile {:.3f} m exceeds --max-p95-m {}\n", p95, o.max_p95_m);
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

CommandAction addListenCommand(CLI::App& app) {
  auto o = std::make_shared<ListenOptions>();
  CLI::App* cmd = app.add_subcommand("listen", "Receive the solution stream of `irbnav run`; with a truth, measure its error");
  cmd->add_option("--from", o->from, "The UDP endpoint to listen on (HOST:PORT, or unix:PATH)")->capture_default_str();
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
  cmd->footer("Exit codes: 0 done (and within the bounds); 1 nothing received, a bound exceeded, a file or socket error; "
              "2 bad usage.");
  return [o]() { return runListen(*o); };
}

}  // namespace irbnav::tools
