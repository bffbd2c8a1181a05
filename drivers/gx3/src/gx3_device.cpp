#include "irbnav/drivers/gx3/gx3_device.hpp"

#include <cstring>

namespace irbnav::drivers::gx3 {

const char* commandOutcomeName(CommandOutcome o) {
  switch (o) {
    case CommandOutcome::kAck: return "ack";
    case CommandOutcome::kNack: return "nack";
    case CommandOutcome::kTimeout: return "timeout";
    case CommandOutcome::kLinkError: return "link error";
    case CommandOutcome::kBadRequest: return "bad request";
  }
  return "unknown";
}

const char* bringUpStepName(BringUpStep s) {
  switch (s) {
    case BringUpStep::kIdle: return "set to idle";
    case BringUpStep::kPing: return "ping";
    case BringUpStep::kDeviceInfo: return "device information";
    case BringUpStep::kCommMode: return "communication mode";
    case BringUpStep::kBaseRates: return "base rates";
    case BringUpStep::kFormats: return "message formats";
    case BringUpStep::kSignalConditioning: return "signal conditioning";
    case BringUpStep::kAhrsFormat: return "AHRS message format";
    case BringUpStep::kGpsFormat: return "GPS message format";
    case BringUpStep::kReadBack: return "format read-back";
    case BringUpStep::kSave: return "save formats";
    case BringUpStep::kStreams: return "stream control";
    case BringUpStep::kResume: return "resume";
    case BringUpStep::kDone: return "done";
  }
  return "unknown";
}

const char* bringUpErrorName(BringUpError e) {
  switch (e) {
    case BringUpError::kNone: return "none";
    case BringUpError::kCommandFailed: return "command failed";
    case BringUpError::kWrongModel: return "not a 3DM-GX3-35";
    case BringUpError::kUnsupportedRate: return "rate does not divide the base rate";
    case BringUpError::kBandwidth: return "format exceeds the link's bandwidth";
    case BringUpError::kFormatMismatch: return "format read back differs";
  }
  return "unknown";
}


std::uint32_t formatBytesPerSecond(Gx3Stream stream, std::span<const FormatEntry> entries, std::uint16_t base_rate_hz) {
  if (entries.empty() || base_rate_hz == 0) return 0;
  // Over one second of base ticks, count the packets (ticks with any field due) and the field bytes.
  const bool ahrs = stream == Gx3Stream::kAhrs;
  std::uint64_t bytes = 0;
  for (std::uint32_t tick = 0; tick < base_rate_hz; ++tick) {
    bool any = false;
    for (const FormatEntry& e : entries) {
      if (e.decimation != 0 && tick % e.decimation == 0) {
        any = true;
        bytes += 2 + (ahrs ? ahrsFieldDataLength(e.descriptor) : gpsFieldDataLength(e.descriptor));
      }
    }
    if (any) bytes += 6;
  }
  return static_cast<std::uint32_t>(bytes);
}

Gx3Device::Gx3Device(hal::ByteStream& port, NowFn now, Gx3Listener& listener, const Gx3DeviceConfig& config)
    : port_(port), now_(now), config_(config), tap_(*this, listener), decoder_(config.decoder) {}

void Gx3Device::Tap::onReply(const CommandReplies& r, const MipPacketView& v) {
  if (device_.waiting_ && !device_.got_reply_ && r.descriptor_set == device_.wait_set_ &&
      r.ackFor(device_.wait_command_) != nullptr) {
    device_.reply_ = r;
    device_.got_reply_ = true;
  }
  user_.onReply(r, v);
}

hal::Status Gx3Device::readOnce(hal::DurationUs timeout_us) {
  std::array<std::uint8_t, 512> buf{};
  const hal::ReadResult r = port_.read(buf, timeout_us);
  if (r.count > 0) {
    const hal::TimeUs t_rx = r.t_rx_us == hal::kTimeUnknownUs ? now_() : r.t_rx_us;
    decoder_.feed(std::span<const std::uint8_t>(buf.data(), r.count), t_rx, tap_);
    return hal::Status::kOk;
  }
  if (r.status == hal::Status::kTimeout || r.status == hal::Status::kOk) {
    decoder_.checkTimeout(now_(), tap_);
    return hal::Status::kTimeout;
  }
  return r.status;
}

hal::Status Gx3Device::pump(hal::DurationUs timeout_us) { return readOnce(timeout_us); }

CommandResult Gx3Device::command(const MipPacket& packet, std::uint8_t command) {
  CommandResult res;
  res.command = command;
  if (!packet.ok()) {
    res.outcome = CommandOutcome::kBadRequest;
    return res;
  }
  res.set = packet.data[2];
  waiting_ = true;
  wait_set_ = res.set;
  wait_command_ = command;
  for (res.attempts = 1; res.attempts <= config_.attempts; ++res.attempts) {
    got_reply_ = false;
    const hal::Status ws = port_.write(packet.bytes());
    if (ws != hal::Status::kOk && ws != hal::Status::kTimeout) {
      res.outcome = CommandOutcome::kLinkError;
      res.link_status = ws;
      break;
    }
    const hal::TimeUs deadline = now_() + config_.command_timeout_us;
    hal::Status rs = hal::Status::kOk;
    while (!got_reply_) {
      const hal::DurationUs left = deadline - now_();
      if (left <= 0) break;
      rs = readOnce(std::min(left, config_.read_slice_us));
      if (rs != hal::Status::kOk && rs != hal::Status::kTimeout) break;
    }
    if (rs != hal::Status::kOk && rs != hal::Status::kTimeout) {
      res.outcome = CommandOutcome::kLinkError;
      res.link_status = rs;
      break;
    }
    if (got_reply_) {
      res.replies = reply_;
      res.outcome = CommandOutcome::kAck;
      for (std::size_t i = 0; i < reply_.ack_count; ++i) {
        if (reply_.acks[i].command == command && reply_.acks[i].code != 0) {
          res.outcome = CommandOutcome::kNack;
          res.nack_code = reply_.acks[i].code;
        }
      }
      break;
    }
    res.outcome = CommandOutcome::kTimeout;
  }
  if (res.attempts > config_.attempts) res.attempts = config_.attempts;
  waiting_ = false;
  return res;
}

CommandResult Gx3Device::changeBaud(std::uint32_t baud, hal::BaudRateControl& port_baud) {
  // The old rate: the device ACKs at it, then switches (docs/mip-protocol.md §3).
  CommandResult old;
  old = command(encodeUartBaud(MipFunction::kRead, 0), kCmdUartBaud);
  const std::uint32_t old_baud = old.ok() && (old.replies.fields & kReplyBaud) ? old.replies.baud : 0;
  CommandResult r = command(encodeUartBaud(MipFunction::kApply, baud), kCmdUartBaud);
  if (!r.ok()) return r;
  if (port_baud.setBaud(baud) != hal::Status::kOk) {
    r.outcome = CommandOutcome::kLinkError;
    r.link_status = hal::Status::kIoError;
    return r;
  }
  const hal::TimeUs settle_end = now_() + config_.baud_settle_us;
  while (now_() < settle_end) readOnce(settle_end - now_());
  decoder_.setPacketTimeout(mipPacketTimeoutUs(baud));
  CommandResult ping = command(encodePing(), kCmdPing);
  if (!ping.ok() && old_baud != 0) {
    port_baud.setBaud(old_baud);  // back to where the device may still be listening
    decoder_.setPacketTimeout(mipPacketTimeoutUs(old_baud));
  }
  return ping.ok() ? r : ping;
}

bool Gx3Device::step(BringUpResult& out, BringUpStep s, const MipPacket& packet, std::uint8_t command) {
  out.step = s;
  out.command = this->command(packet, command);
  if (!out.command.ok()) {
    out.error = BringUpError::kCommandFailed;
    return false;
  }
  return true;
}

BringUpResult Gx3Device::bringUp(const StreamRequest& req) {
  BringUpResult out;
  if (!step(out, BringUpStep::kIdle, encodeSetIdle(), kCmdSetIdle)) return out;
  if (!step(out, BringUpStep::kPing, encodePing(), kCmdPing)) return out;
  if (!step(out, BringUpStep::kDeviceInfo, encodeGetDeviceInfo(), kCmdGetDeviceInfo)) return out;
  out.device_info = out.command.replies.device_info;
  if (std::strncmp(out.device_info.model_number.data(), "6225", 4) != 0) {
    out.error = BringUpError::kWrongModel;
    return out;
  }
  if (!step(out, BringUpStep::kCommMode, encodeCommunicationMode(MipFunction::kRead, 0), kCmdCommunicationMode)) {
    return out;
  }
  if (out.command.replies.comm_mode != 1 &&
      !step(out, BringUpStep::kCommMode, encodeCommunicationMode(MipFunction::kApply, 1), kCmdCommunicationMode)) {
    return out;
  }
  if (!step(out, BringUpStep::kBaseRates, encodeGetAhrsBaseRate(), kCmdAhrsBaseRate)) return out;
  out.ahrs_base_rate_hz = out.command.replies.ahrs_base_rate_hz;
  if (!step(out, BringUpStep::kBaseRates, encodeGetGpsBaseRate(), kCmdGpsBaseRate)) return out;
  out.gps_base_rate_hz = out.command.replies.gps_base_rate_hz;

  // Formats from the request, decimations from the device's own base rates (docs/mip-protocol.md §3, bring-up).
  out.step = BringUpStep::kFormats;
  if ((req.ahrs_rate_hz != 0 && (out.ahrs_base_rate_hz == 0 || out.ahrs_base_rate_hz % req.ahrs_rate_hz != 0)) ||
      (req.gps_rate_hz != 0 && (out.gps_base_rate_hz == 0 || out.gps_base_rate_hz % req.gps_rate_hz != 0))) {
    out.error = BringUpError::kUnsupportedRate;
    return out;
  }
  const auto ahrs_dec = static_cast<std::uint16_t>(req.ahrs_rate_hz ? out.ahrs_base_rate_hz / req.ahrs_rate_hz : 0);
  const auto gps_dec = static_cast<std::uint16_t>(req.gps_rate_hz ? out.gps_base_rate_hz / req.gps_rate_hz : 0);
  auto add = [](std::array<FormatEntry, 8>& f, std::uint8_t& n, std::uint8_t d, std::uint16_t dec) { f[n++] = {d, dec}; };
  if (ahrs_dec != 0) {
    add(out.ahrs_format, out.ahrs_count, req.increments ? kFieldDeltaTheta : kFieldScaledAccel, ahrs_dec);
    add(out.ahrs_format, out.ahrs_count, req.increments ? kFieldDeltaVelocity : kFieldScaledGyro, ahrs_dec);
    if (req.magnetometer) add(out.ahrs_format, out.ahrs_count, kFieldScaledMag, ahrs_dec);
    if (req.quaternion) add(out.ahrs_format, out.ahrs_count, kFieldQuaternion, ahrs_dec);
    if (req.gps_correlation) add(out.ahrs_format, out.ahrs_count, kFieldGpsCorrelationTimestamp, ahrs_dec);
    add(out.ahrs_format, out.ahrs_count, kFieldInternalTimestamp, ahrs_dec);  // always: the sampling time
  }
  if (gps_dec != 0) {
    for (std::uint8_t d : {kFieldGpsLlh, kFieldGpsNedVelocity, kFieldGpsTime, kFieldGpsFixInfo}) {
      add(out.gps_format, out.gps_count, d, gps_dec);
    }
  }
  const std::span<const FormatEntry> ahrs_f(out.ahrs_format.data(), out.ahrs_count);
  const std::span<const FormatEntry> gps_f(out.gps_format.data(), out.gps_count);
  out.load_bytes_per_s = formatBytesPerSecond(Gx3Stream::kAhrs, ahrs_f, out.ahrs_base_rate_hz) +
                         formatBytesPerSecond(Gx3Stream::kGps, gps_f, out.gps_base_rate_hz);
  out.capacity_bytes_per_s = req.baud ? linkBytesPerSecond(req.baud) : 0;
  if (req.baud != 0 && static_cast<std::uint64_t>(out.load_bytes_per_s) * 10 > static_cast<std::uint64_t>(out.capacity_bytes_per_s) * 9) {
    out.error = BringUpError::kBandwidth;  // refuse what the link cannot carry, with a 10 % margin
    return out;
  }
  if (req.increments && ahrs_dec != 0) {
    // Δθ/Δv must come at the orientation-calculation rate (docs/mip-protocol.md §2.2): set it to the requested rate.
    if (!step(out, BringUpStep::kSignalConditioning, encodeSignalConditioning(MipFunction::kRead, SignalConditioning{}),
              kCmdSignalConditioning)) {
      return out;
    }
    SignalConditioning s = out.command.replies.signal_conditioning;
    if (s.orientation_decimation != ahrs_dec) {
      s.orientation_decimation = ahrs_dec;
      if (!step(out, BringUpStep::kSignalConditioning, encodeSignalConditioning(MipFunction::kApply, s),
                kCmdSignalConditioning)) {
        return out;
      }
    }
  }
  if (ahrs_dec != 0 && !step(out, BringUpStep::kAhrsFormat,
                             encodeMessageFormat(Gx3Stream::kAhrs, MipFunction::kApply, ahrs_f), kCmdAhrsMessageFormat)) {
    return out;
  }
  if (gps_dec != 0 && !step(out, BringUpStep::kGpsFormat,
                            encodeMessageFormat(Gx3Stream::kGps, MipFunction::kApply, gps_f), kCmdGpsMessageFormat)) {
    return out;
  }
  if (ahrs_dec != 0) {
    if (!step(out, BringUpStep::kReadBack, encodeMessageFormat(Gx3Stream::kAhrs, MipFunction::kRead, {}),
              kCmdAhrsMessageFormat)) {
      return out;
    }
    const MessageFormat& back = out.command.replies.ahrs_format;
    bool same = back.count == out.ahrs_count;
    for (std::size_t i = 0; same && i < back.count; ++i) {
      same = back.entries[i].descriptor == out.ahrs_format[i].descriptor &&
             back.entries[i].decimation == out.ahrs_format[i].decimation;
    }
    if (!same) {
      out.error = BringUpError::kFormatMismatch;
      return out;
    }
  }
  if (req.save_as_startup) {
    if (ahrs_dec != 0 && !step(out, BringUpStep::kSave, encodeMessageFormat(Gx3Stream::kAhrs, MipFunction::kSave, {}),
                               kCmdAhrsMessageFormat)) {
      return out;
    }
    if (gps_dec != 0 && !step(out, BringUpStep::kSave, encodeMessageFormat(Gx3Stream::kGps, MipFunction::kSave, {}),
                              kCmdGpsMessageFormat)) {
      return out;
    }
  }
  const Gx3Stream ahrs_dev[] = {Gx3Stream::kAhrs};
  const Gx3Stream gps_dev[] = {Gx3Stream::kGps};
  if (!step(out, BringUpStep::kStreams, encodeStreamControl(MipFunction::kApply, ahrs_dev, ahrs_dec != 0), kCmdStreamControl) ||
      !step(out, BringUpStep::kStreams, encodeStreamControl(MipFunction::kApply, gps_dev, gps_dec != 0), kCmdStreamControl)) {
    return out;
  }
  if (ahrs_dec != 0) decoder_.setNominalAhrsPeriod(1'000'000 * static_cast<hal::DurationUs>(ahrs_dec) / out.ahrs_base_rate_hz);
  if (!step(out, BringUpStep::kResume, encodeResume(), kCmdResume)) return out;
  out.step = BringUpStep::kDone;
  return out;
}

}  // namespace irbnav::drivers::gx3
