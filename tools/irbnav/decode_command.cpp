// `irbnav decode FILE`: decodes a GX3-35 capture (raw .bin or timestamped .irbcap, docs/formats.md) through
// the driver's receive path and prints what it holds: framing counters, packets per descriptor set, fields
// per set, rejected packets by reason, samples, device-time span; optionally the AHRS and GPS data as CSV.
#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include <fmt/core.h>
#include <fmt/os.h>

#include "commands.hpp"
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/platform/replay/capture_reader.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

namespace gx3 = drivers::gx3;

struct DecodeOptions {
  std::string file;
  std::string csv;
  std::string gps_csv;
  bool prefer_increments = false;
};

std::string cell(bool present, double v) { return present ? fmt::format("{:.9g}", v) : std::string(); }

class DecodeListener final : public gx3::Gx3Listener {
 public:
  std::map<std::uint8_t, std::uint64_t> sets;
  std::map<std::pair<std::uint8_t, std::uint8_t>, std::uint64_t> fields;
  std::map<std::pair<std::uint8_t, std::uint8_t>, std::uint64_t> nacks;  // (set, command) → count
  hal::TimeUs first_ahrs_us = hal::kTimeUnknownUs, last_ahrs_us = hal::kTimeUnknownUs;
  TextWriter* ahrs_csv = nullptr;  // checked writers (nav_files.hpp): a failed write is reported at close
  TextWriter* gps_csv = nullptr;

  void onPacket(const gx3::MipPacketView& p) override {
    ++sets[p.descriptor_set];
    gx3::MipFieldIterator it(p.payload);
    gx3::MipField f;
    while (it.next(f)) ++fields[{p.descriptor_set, f.descriptor}];
  }
  void onReply(const gx3::CommandReplies& r, const gx3::MipPacketView& p) override {
    for (std::size_t i = 0; i < r.ack_count; ++i) {
      if (r.acks[i].code != 0) ++nacks[{p.descriptor_set, r.acks[i].command}];
    }
  }
  void onAhrs(const gx3::AhrsPacket& p, hal::TimeUs t_meas_us, const gx3::MipPacketView& v) override {
    if (p.fields & gx3::kHasTimestamp) {
      if (first_ahrs_us == hal::kTimeUnknownUs) first_ahrs_us = t_meas_us;
      last_ahrs_us = t_meas_us;
    }
    if (ahrs_csv == nullptr) return;
    const double g = gx3::kGx3GravityMps2;
    std::string line = fmt::format("{},{},{}", t_meas_us == hal::kTimeUnknownUs ? std::string() : std::to_string(t_meas_us),
                                   v.t_rx_us == hal::kTimeUnknownUs ? std::string() : std::to_string(v.t_rx_us),
                                   (p.fields & gx3::kHasTimestamp) ? std::to_string(p.timestamp_ticks) : std::string());
    auto add3 = [&](bool has, const std::array<float, 3>& a, double scale) {
      for (float x : a) line += "," + cell(has, static_cast<double>(x) * scale);
    };
    add3(p.fields & gx3::kHasAccel, p.accel_g, g);
    add3(p.fields & gx3::kHasGyro, p.gyro_radps, 1.0);
    add3(p.fields & gx3::kHasMag, p.mag_gauss, 1.0);
    add3(p.fields & gx3::kHasDeltaTheta, p.delta_theta_rad, 1.0);
    add3(p.fields & gx3::kHasDeltaVelocity, p.delta_velocity_gs, g);
    for (float x : p.q) line += "," + cell(p.fields & gx3::kHasQuaternion, static_cast<double>(x));
    add3(p.fields & gx3::kHasEuler, p.euler_rad, 1.0);
    line += "," + cell(p.fields & gx3::kHasGpsCorrelation, p.gps_time.time_of_week_s);
    line += "," + ((p.fields & gx3::kHasGpsCorrelation) ? std::to_string(p.gps_time.week) : std::string());
    ahrs_csv->line(line);
  }
  void onGnss(const hal::GnssFix& f) override {
    if (gps_csv == nullptr) return;
    auto v = [&](std::uint16_t bit, double x) { return cell((f.valid & bit) != 0, x); };
    gps_csv->line(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", f.t_meas_us,
                             f.t_rx_us == hal::kTimeUnknownUs ? std::string() : std::to_string(f.t_rx_us),
                             v(hal::kGnssValidLatLon, f.lat_deg), v(hal::kGnssValidLatLon, f.lon_deg),
                             v(hal::kGnssValidEllipsoidHeight, f.h_ellipsoid_m), v(hal::kGnssValidMslHeight, f.h_msl_m),
                             v(hal::kGnssValidHorizontalAccuracy, f.horizontal_accuracy_m),
                             v(hal::kGnssValidVerticalAccuracy, f.vertical_accuracy_m),
                             v(hal::kGnssValidVelocity, f.v_ned_mps[0]), v(hal::kGnssValidVelocity, f.v_ned_mps[1]),
                             v(hal::kGnssValidVelocity, f.v_ned_mps[2]),
                             (f.valid & hal::kGnssValidFixType) ? std::to_string(static_cast<int>(f.fix_type)) : "",
                             (f.valid & hal::kGnssValidSvCount) ? std::to_string(f.sv_count) : "",
                             v(hal::kGnssValidTimeOfWeek, f.time_of_week_s),
                             (f.valid & hal::kGnssValidWeek) ? std::to_string(f.week) : ""));
  }
};

const char* setName(std::uint8_t set) {
  switch (set) {
    case 0x01: return "base replies";
    case 0x0C: return "3DM replies";
    case 0x7F: return "system replies";
    case 0x80: return "AHRS data";
    case 0x81: return "GPS data";
    default: return "not a GX3-35 set: ignored";
  }
}

int run(const DecodeOptions& o) {
  platform::replay::CaptureReplayStream in;
  std::string err;
  if (!in.open(o.file, err)) {
    fmt::print(stderr, "irbnav decode: {}\n", err);
    return 1;
  }
  DecodeListener listener;
  TextWriter ahrs_csv, gps_csv;
  auto open_csv = [&err](const std::string& path, const char* header, TextWriter& out) {
    if (path.empty()) return true;
    if (!out.open(path, err)) {
      fmt::print(stderr, "irbnav decode: {}\n", err);
      return false;
    }
    writeHeader(out, "", header);
    return true;
  };
  if (!open_csv(o.csv,
               "t_meas_us,t_rx_us,ticks,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps,mx_gauss,my_gauss,"
               "mz_gauss,dthx_rad,dthy_rad,dthz_rad,dvx_mps,dvy_mps,dvz_mps,q0,q1,q2,q3,roll_rad,pitch_rad,"
               "yaw_rad,gps_tow_s,gps_week",
               ahrs_csv) ||
      !open_csv(o.gps_csv,
               "t_meas_us,t_rx_us,lat_deg,lon_deg,h_ellipsoid_m,h_msl_m,hacc_m,vacc_m,vn_mps,ve_mps,vd_mps,"
               "fix_type,sv_count,gps_tow_s,gps_week",
               gps_csv)) {
    return 1;
  }
  if (ahrs_csv.isOpen()) listener.ahrs_csv = &ahrs_csv;
  if (gps_csv.isOpen()) listener.gps_csv = &gps_csv;

  gx3::Gx3DecoderConfig cfg;
  cfg.prefer_increments = o.prefer_increments;
  gx3::Gx3StreamDecoder decoder(cfg);
  std::array<std::uint8_t, 4096> buf{};
  hal::ReadResult r;
  while ((r = in.read(buf, 0)).count > 0) {
    decoder.feed(std::span<const std::uint8_t>(buf.data(), r.count), r.t_rx_us, listener);
    if (ahrs_csv.failed() || gps_csv.failed()) break;  // a full disk or a closed pipe: reported below
  }
  decoder.finish(listener);
  std::string write_err;
  const bool written = (!ahrs_csv.isOpen() || ahrs_csv.close(write_err)) && (!gps_csv.isOpen() || gps_csv.close(write_err));
  if (!written) {
    fmt::print(stderr, "irbnav decode: {}\n", write_err);
    return 1;
  }
  // With a CSV on standard output (-), the report goes to standard error.
  std::FILE* info = o.csv == "-" || o.gps_csv == "-" ? stderr : stdout;
  const std::uint64_t bytes = in.bytesRead();
  const gx3::MipParserCounters& fc = decoder.framing();
  const gx3::Gx3DecodeCounters& dc = decoder.counters();

  fmt::print(info, "{}: {} capture, {} bytes\n", o.file,
             in.format() == platform::replay::CaptureFormat::kRaw ? "raw" : "timestamped", bytes);
  if (const auto* ts = in.timestamped()) {
    for (const std::string& l : ts->headerLines()) {
      fmt::print(info, "  header: {}\n", platform::posix::printableText(l, 200));
    }
    fmt::print(info, "  records: {} sent by the host, {} link events\n", in.sentRecords(), in.eventRecords());
  }
  fmt::print(info, "framing: {} packets, {} checksum failures, {} bad field lengths, {} timeouts, {} resyncs, "
             "{} bytes skipped, {} truncated at the end\n",
             fc.packets, fc.checksum_failures, fc.bad_field_lengths, fc.timeouts, fc.resyncs, fc.bytes_skipped,
             fc.truncated);
  for (const auto& [set, n] : listener.sets) fmt::print(info, "  set 0x{:02X}: {:>8} packets  ({})\n", set, n, setName(set));
  for (const auto& [key, n] : listener.fields) {
    if (key.first != 0x80 && key.first != 0x81) continue;
    const bool known = key.first == 0x80 ? gx3::isKnownAhrsField(key.second) : gx3::isKnownGpsField(key.second);
    fmt::print(info, "  field 0x{:02X} 0x{:02X}: {:>8}{}\n", key.first, key.second, n,
               known ? "" : "  (not a GX3-35 field: skipped by length)");
  }
  fmt::print(info, "decode: {} AHRS, {} GPS, {} reply packets accepted; {} rejected ({} malformed, {} non-finite, "
             "{} out of range, {} beyond the sensor's range); {} unknown fields skipped; {} packets of unknown sets "
             "ignored\n",
             dc.ahrs_packets, dc.gps_packets, dc.reply_packets,
             dc.malformed + dc.non_finite + dc.out_of_range + dc.accel_beyond_range + dc.gyro_beyond_range,
             dc.malformed, dc.non_finite, dc.out_of_range, dc.accel_beyond_range + dc.gyro_beyond_range,
             dc.unknown_fields, dc.unknown_sets);
  for (const auto& [key, n] : listener.nacks) {
    fmt::print(info, "  NACKs of command 0x{:02X} 0x{:02X}: {}\n", key.first, key.second, n);
  }
  fmt::print(info, "samples: {} IMU, {} attitude, {} GNSS fixes; {} AHRS packets without a device timestamp; "
             "{} gaps in device time, {} steps back (re-anchored)\n",
             dc.imu_samples, dc.attitude_samples, dc.gnss_fixes, dc.untimed_ahrs, dc.ahrs_gaps, dc.clock_steps_back);
  if (listener.first_ahrs_us != hal::kTimeUnknownUs && dc.ahrs_packets > dc.untimed_ahrs + 1) {
    const double span_s = hal::durationToSeconds(listener.last_ahrs_us - listener.first_ahrs_us);
    fmt::print(info, "device time: {:.3f} s spanned, {} counter wraps, {:.1f} timed AHRS packets/s\n", span_s,
               decoder.ticks().wraps(), span_s > 0 ? static_cast<double>(dc.ahrs_packets - dc.untimed_ahrs - 1) / span_s : 0.0);
  }
  if (!o.csv.empty()) fmt::print(info, "AHRS CSV: {}\n", o.csv);
  if (!o.gps_csv.empty()) fmt::print(info, "GPS CSV: {}\n", o.gps_csv);

  int rc = 0;
  if (!in.error().empty()) {
    fmt::print(stderr, "irbnav decode: {}\n", in.error());
    if (!in.truncated()) rc = 1;  // a truncated last record is what a killed capture leaves: reported, not fatal
  }
  if (bytes > 0 && fc.packets == 0) {
    fmt::print(stderr,
               "irbnav decode: {}: not a MIP capture: no valid packet in {} bytes (expected packets starting "
               "75 65 with valid Fletcher checksums)\n",
               o.file, bytes);
    rc = 1;
  }
  if (bytes == 0) {
    fmt::print(stderr, "irbnav decode: {}: the capture holds no bytes\n", o.file);
    rc = 1;
  }
  return rc;
}

}  // namespace

CommandAction addDecodeCommand(CLI::App& app) {
  auto opts = std::make_shared<DecodeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "decode", "Decode a GX3-35 capture (raw .bin or timestamped .irbcap) and print what it holds");
  cmd->add_option("file", opts->file, "Capture file (format detected from its first bytes)")->required();
  cmd->add_option("--csv", opts->csv, "Write the AHRS packets as CSV (SI units; columns in docs/formats.md; - for standard output)");
  cmd->add_option("--gps-csv", opts->gps_csv, "Write the GPS fixes as CSV (columns in docs/formats.md)");
  cmd->add_flag("--prefer-increments", opts->prefer_increments,
                "Count Δθ/Δv samples where a packet holds both rates and increments");
  cmd->footer("Exit code 0 when the file decoded (a truncated last record is reported but not fatal), 1 when it\n"
              "cannot be read, holds no MIP packet or has a corrupt record, 2 on bad usage.");
  return [opts]() { return run(*opts); };
}

}  // namespace irbnav::tools
