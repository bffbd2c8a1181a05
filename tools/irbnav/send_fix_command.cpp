// `irbnav send-fix`: fixes from a CSV as signed fix datagrams (docs/formats.md), each sent at its arrival
// time in real time, by UDP, a Unix socket or a serial line (COBS frames), stamped by a sender clock that may
// be offset and drift (to test the rig's estimate), with forged, replayed, implausible and malformed datagrams
// on request (the bench test's attacks).
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"
#include "irbnav/drivers/fixlink/fix_datagram.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/platform/posix/serial_port.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

namespace fl = drivers::fixlink;
namespace px = platform::posix;

struct SendFixOptions {
  std::string fixes;
  std::string key;
  std::string to = "127.0.0.1:5600";
  std::uint32_t baud = 115'200;
  std::int64_t t0_mono_us = INT64_MIN;
  double start_at_s = std::numeric_limits<double>::quiet_NaN();
  double clock_offset_s = 0.0;
  double clock_skew_ppm = 0.0;
  std::uint64_t first_sequence = 1;
  std::uint32_t forge_every = 0, replay_every = 0, malform_every = 0, implausible_every = 0;
  bool no_attitude = false;
  bool quiet = false;
};

int runSendFix(const SendFixOptions& o) {
  std::string err;
  std::vector<hal::AbsoluteFix> fixes;
  if (!readFixes(o.fixes, fixes, err)) {
    fmt::print(stderr, "irbnav send-fix: {}\n", err);
    return 1;
  }
  px::FixKey key;
  if (!px::loadFixKeyFile(o.key, key, err)) {
    fmt::print(stderr, "irbnav send-fix: {}\n", err);
    return 1;
  }
  const px::HmacSha256Authenticator auth(key);
  px::FixKey wrong = key;
  wrong.bytes[0] ^= 0x5A;  // the forger's key: one byte off
  const px::HmacSha256Authenticator forger(wrong);
  // A serial line (the firmware's UART1) takes each datagram as a COBS frame (docs/formats.md, "Fix frames on
  // a serial line"); a socket takes it as one datagram.
  const std::string serial_prefix = "serial:";
  const bool serial = o.to.rfind(serial_prefix, 0) == 0;
  px::SerialPort port;
  px::DatagramEndpoint to;
  px::DatagramSocket sock;
  if (serial) {
    if (!port.open(o.to.substr(serial_prefix.size()), o.baud)) {
      fmt::print(stderr, "irbnav send-fix: {}\n", port.error());
      return 1;
    }
  } else if (!px::parseDatagramEndpoint(o.to, to, err) || !sock.connect(to, err)) {
    fmt::print(stderr, "irbnav send-fix: {}\n", err);
    return 1;
  }
  if (fixes.empty()) {
    fmt::print(stderr, "irbnav send-fix: {}: no fix to send\n", o.fixes);
    return 1;
  }
  // The CSV's t = 0 on this machine's monotonic clock: given; or such that the CSV's --start-at-s is now; or
  // such that the first fix goes at once.
  hal::TimeUs t0 = hal::monotonicNow() - fixes.front().t_rx_us;
  if (o.t0_mono_us != INT64_MIN) t0 = o.t0_mono_us;
  if (std::isfinite(o.start_at_s)) t0 = hal::monotonicNow() - hal::secondsToDuration(o.start_at_s);
  const auto sender = [&](hal::TimeUs mono_us) {
    const double drift = static_cast<double>(mono_us - t0) * o.clock_skew_ppm * 1e-6;
    return mono_us + hal::secondsToDuration(o.clock_offset_s) + static_cast<hal::TimeUs>(std::llround(drift));
  };
  px::installInterruptHandler();
  std::uint64_t seq = o.first_sequence, good = 0, forged = 0, replayed = 0, implausible = 0, failed = 0;
  std::array<std::uint64_t, 3> malformed{};  // cut, bad version, flipped bit
  std::array<std::uint8_t, fl::kFixDatagramBytes> previous{};
  bool have_previous = false;
  hal::DurationUs worst_late_us = 0;
  auto transmit = [&](std::span<const std::uint8_t> d) {
    if (!serial) {
      if (!sock.send(d)) ++failed;
      return;
    }
    std::array<std::uint8_t, fl::kFixFrameBytes> frame{};
    const std::size_t n = fl::encodeCobsFrame(d, frame);
    if (port.write(std::span<const std::uint8_t>(frame.data(), n)) != hal::Status::kOk) ++failed;
  };
  for (std::size_t i = 0; i < fixes.size() && !px::interruptRequested(); ++i) {
    const hal::AbsoluteFix& f = fixes[i];
    const hal::TimeUs due = t0 + f.t_rx_us;
    while (!px::interruptRequested()) {
      const hal::TimeUs left = due - hal::monotonicNow();
      if (left <= 0) break;
      std::this_thread::sleep_for(std::chrono::microseconds(std::min<hal::TimeUs>(left, 50'000)));
    }
    const hal::TimeUs now = hal::monotonicNow();
    worst_late_us = std::max(worst_late_us, now - due);
    fl::FixDatagram d;
    d.sequence = seq++;
    d.t_capture_us = sender(t0 + f.t_meas_us);
    d.t_send_us = std::max(sender(now), d.t_capture_us);
    d.p_n_m = f.p_n_m;
    d.has_attitude = f.has_attitude && !o.no_attitude;
    for (std::size_t k = 0; k < 4; ++k) d.q_nb[k] = static_cast<float>(f.q_nb[k]);
    d.sigma_pos_m = static_cast<float>(f.sigma_pos_m);
    d.sigma_att_rad = static_cast<float>(f.sigma_att_rad);
    const std::uint64_t n = i + 1;
    std::array<std::uint8_t, fl::kFixDatagramBytes> b{};
    if (o.forge_every != 0 && n % o.forge_every == 0) {  // before the real one: the attacker is quicker
      fl::FixDatagram lie = d;
      lie.p_n_m[0] += 10.0;
      fl::encodeFixDatagram(lie, forger, b);
      transmit(b);
      ++forged;
    }
    fl::encodeFixDatagram(d, auth, b);
    transmit(b);
    ++good;
    if (o.replay_every != 0 && n % o.replay_every == 0 && have_previous) {
      transmit(previous);
      ++replayed;
    }
    if (o.implausible_every != 0 && n % o.implausible_every == 0) {
      // Authentic, fresh and on time, but what no IRB service produces: 1e300 m east (a fix door's plausibility).
      fl::FixDatagram absurd = d;
      absurd.sequence = seq++;
      absurd.p_n_m[0] = 1e300;
      std::array<std::uint8_t, fl::kFixDatagramBytes> a{};
      fl::encodeFixDatagram(absurd, auth, a);
      transmit(a);
      ++implausible;
    }
    if (o.malform_every != 0 && n % o.malform_every == 0) {
      std::array<std::uint8_t, fl::kFixDatagramBytes> m = b;
      const std::size_t kind = (n / o.malform_every) % 3;
      switch (kind) {
        case 0: transmit(std::span<const std::uint8_t>(m.data(), 40)); break;  // cut short
        case 1: m[4] = 9; transmit(m); break;                                   // unknown version
        default: m[40] ^= 0x01; transmit(m); break;                             // a bit flipped in transit
      }
      ++malformed[kind];
    }
    previous = b;
    have_previous = true;
    if (!o.quiet) {
      fmt::print(stderr, "\rsent {} of {} fixes", i + 1, fixes.size());
    }
  }
  if (!o.quiet) fmt::print(stderr, "\n");
  fmt::print("irbnav send-fix: {} fixes to {}: {} signed, {} forged, {} replayed, {} implausible, {} cut, {} "
             "bad-version, {} flipped; {} sends failed; worst lateness {:.1f} ms{}\n",
             fixes.size(), o.to, good, forged, replayed, implausible, malformed[0], malformed[1], malformed[2], failed,
             static_cast<double>(worst_late_us) * 1e-3, px::interruptRequested() ? "; stopped by the user" : "");
  return 0;
}

}  // namespace

CommandAction addSendFixCommand(CLI::App& app) {
  auto o = std::make_shared<SendFixOptions>();
  CLI::App* cmd = app.add_subcommand("send-fix", "Send fixes from a CSV as signed fix datagrams, each at its arrival time");
  cmd->add_option("--fixes", o->fixes, "Fixes CSV (docs/formats.md): each is sent at its t_arrival_s")->required();
  cmd->add_option("--key", o->key, "The pre-shared key file (hex digits, mode 0600)")->required();
  cmd->add_option("--to", o->to,
                  "Where to send: HOST:PORT or unix:PATH (datagrams), or serial:PATH (a serial port, each datagram a "
                  "COBS frame: the firmware's UART1)")
      ->capture_default_str();
  cmd->add_option("--baud", o->baud, "serial: the line's rate, baud")
      ->check(CLI::Range(1'200u, 4'000'000u))
      ->capture_default_str();
  cmd->add_option("--t0-mono-us", o->t0_mono_us,
                  "This machine's CLOCK_MONOTONIC, µs, at the CSV's t = 0 (default: the first fix goes at once)");
  cmd->add_option("--start-at-s", o->start_at_s, "The CSV's time that is now, s (e.g. 0: its t = 0 is when send-fix starts)")
      ->excludes("--t0-mono-us");
  cmd->add_option("--clock-offset-s", o->clock_offset_s, "The sender clock's offset from the monotonic clock, s")
      ->capture_default_str();
  cmd->add_option("--clock-skew-ppm", o->clock_skew_ppm, "... and its drift, ppm")->capture_default_str();
  cmd->add_option("--first-sequence", o->first_sequence, "The first sequence number")->capture_default_str();
  cmd->add_option("--forge-every", o->forge_every, "Attack: before every Nth fix, a forgery (another key, 10 m off)");
  cmd->add_option("--replay-every", o->replay_every, "Attack: after every Nth fix, the previous datagram again");
  cmd->add_option("--malform-every", o->malform_every, "Attack: after every Nth fix, a malformed datagram (cut, bad version, flipped bit)");
  cmd->add_option("--implausible-every", o->implausible_every,
                  "Attack: after every Nth fix, an authentic fix no IRB service produces (1e300 m east)");
  cmd->add_flag("--no-attitude", o->no_attitude, "Send position-only fixes");
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->footer("Exit codes: 0 sent (a send refused by the network is counted, not fatal); 1 unreadable fixes, key or "
              "endpoint; 2 bad usage.");
  return [o]() { return runSendFix(*o); };
}

}  // namespace irbnav::tools
