// Gx3DeviceModel's command handling (gx3_device_model.hpp): Base, 3DM and System sets, with the DCP's
// ACK/NACK codes. The data side (streaming, polls, faults, output queue) is in gx3_device_model.cpp.
#include <cstring>

#include "irbnav/drivers/gx3/gx3_device_model.hpp"

namespace irbnav::drivers::gx3 {

namespace {

constexpr std::uint32_t kBauds[] = {9600, 19200, 115200, 230400, 460800, 921600};  // DCP p. 60
constexpr std::uint8_t kNackUnknown = static_cast<std::uint8_t>(MipAckCode::kUnknownCommand);
constexpr std::uint8_t kNackParam = static_cast<std::uint8_t>(MipAckCode::kParameterInvalid);

void ackField(MipPacketBuilder& b, std::uint8_t command, std::uint8_t code) {
  BeWriter& w = b.beginField(kFieldAckNack);
  w.u8(command);
  w.u8(code);
}

void writeString(BeWriter& w, const char* s) {
  std::array<std::uint8_t, kDeviceInfoStringSize> field{};
  field.fill(' ');
  const std::size_t n = std::min(std::strlen(s), field.size());
  std::memcpy(field.data() + field.size() - n, s, n);  // right-justified (DCP p. 31)
  w.raw(field);
}

bool readEntries(BeReader& r, std::size_t count, std::array<FormatEntry, kMaxFormatEntries>& out) {
  if (count > kMaxFormatEntries) return false;
  for (std::size_t i = 0; i < count; ++i) {
    out[i].descriptor = r.u8();
    out[i].decimation = r.u16();
  }
  return r.ok();
}

}  // namespace

std::uint8_t Gx3DeviceModel::handle(std::uint8_t set, const MipField& f, MipPacketBuilder& reply) {
  if (set == kSetBase) return handleBase(f, reply);
  if (set == kSet3dm) return handle3dm(f, reply);
  // System set 0x7F (DCP pp. 69-70).
  if (f.descriptor != kCmdCommunicationMode) {
    ackField(reply, f.descriptor, kNackUnknown);
    return kNackUnknown;
  }
  BeReader r(f.data);
  const std::uint8_t function = r.u8();
  if (function == static_cast<std::uint8_t>(MipFunction::kRead)) {
    ackField(reply, f.descriptor, 0);
    reply.beginField(0x90).u8(1);
    return 0;
  }
  const std::uint8_t mode = r.u8();
  const std::uint8_t code = (r.ok() && function == 1 && mode == 1) ? 0 : kNackParam;
  ackField(reply, f.descriptor, code);
  return code;
}

std::uint8_t Gx3DeviceModel::handleBase(const MipField& f, MipPacketBuilder& reply) {
  switch (f.descriptor) {
    case kCmdPing: break;
    case kCmdSetIdle: idle_ = true; break;
    case kCmdResume: idle_ = false; break;
    case kCmdDeviceReset:
      defaultFormat(true);
      defaultFormat(false);
      ahrs_on_ = gps_on_ = true;
      idle_ = false;
      break;
    case kCmdGetDeviceInfo: {
      ackField(reply, f.descriptor, 0);
      BeWriter& w = reply.beginField(0x81);
      w.u16(identity_.firmware_version);
      for (const char* s : {identity_.model_name, identity_.model_number, identity_.serial_number,
                            identity_.lot_number, identity_.options}) {
        writeString(w, s);
      }
      return 0;
    }
    case kCmdGetDescriptorSets: {
      ackField(reply, f.descriptor, 0);
      BeWriter& w = reply.beginField(0x82);
      for (std::uint8_t d : {kCmdPing, kCmdSetIdle, kCmdGetDeviceInfo, kCmdGetDescriptorSets, kCmdBuiltInTest, kCmdResume,
                             kCmdDeviceReset}) {
        w.u16(static_cast<std::uint16_t>(0x0100 | d));
      }
      for (std::uint8_t d : {kCmdPollAhrs, kCmdPollGps, kCmdAhrsBaseRate, kCmdGpsBaseRate, kCmdAhrsMessageFormat,
                             kCmdGpsMessageFormat, kCmdStreamControl, kCmdStartupSettings, kCmdGpsDynamicsMode,
                             kCmdSignalConditioning, kCmdAhrsTimestamp, kCmdUartBaud, kCmdDeviceStatus}) {
        w.u16(static_cast<std::uint16_t>(0x0C00 | d));
      }
      w.u16(0x7F10);
      for (std::uint8_t d = 0x04; d <= 0x12; ++d) {
        if (isKnownAhrsField(d)) w.u16(static_cast<std::uint16_t>(0x8000 | d));
      }
      for (std::uint8_t d = 0x03; d <= 0x0D; ++d) w.u16(static_cast<std::uint16_t>(0x8100 | d));
      return 0;
    }
    case kCmdBuiltInTest:
      ackField(reply, f.descriptor, 0);
      reply.beginField(0x83).u32(0);  // all tests pass
      return 0;
    default: ackField(reply, f.descriptor, kNackUnknown); return kNackUnknown;
  }
  ackField(reply, f.descriptor, 0);
  return 0;
}

bool Gx3DeviceModel::formatValid(bool ahrs, std::span<const FormatEntry> entries) const {
  for (const FormatEntry& e : entries) {
    if (e.decimation == 0) return false;
    if (ahrs) {
      if (!isKnownAhrsField(e.descriptor)) return false;
      // Δθ/Δv only at the orientation-calculation rate (docs/mip-protocol.md §2.2).
      if ((e.descriptor == kFieldDeltaTheta || e.descriptor == kFieldDeltaVelocity) &&
          e.decimation != signal_.orientation_decimation) {
        return false;
      }
    } else {
      if (!isKnownGpsField(e.descriptor)) return false;
      if (e.descriptor == kFieldGpsHardwareStatus && e.decimation != identity_.gps_base_rate_hz) return false;  // 1 Hz
    }
  }
  return true;
}

std::uint8_t Gx3DeviceModel::handleFormat(bool ahrs, const MipField& f, MipPacketBuilder& reply) {
  BeReader r(f.data);
  const std::uint8_t function = r.u8();
  auto& format = ahrs ? ahrs_format_ : gps_format_;
  auto& count = ahrs ? ahrs_count_ : gps_count_;
  auto& saved = ahrs ? saved_ahrs_ : saved_gps_;
  auto& saved_count = ahrs ? saved_ahrs_count_ : saved_gps_count_;
  std::uint8_t code = 0;
  switch (function) {
    case 1: {
      const std::uint8_t n = r.u8();
      std::array<FormatEntry, kMaxFormatEntries> entries{};
      if (!r.ok() || f.data.size() != 2u + 3u * n || !readEntries(r, n, entries) ||
          !formatValid(ahrs, std::span<const FormatEntry>(entries.data(), n))) {
        code = kNackParam;  // the whole command is refused if one descriptor is invalid (docs/mip-protocol.md §2.2)
        break;
      }
      format = entries;  // a write replaces the whole format (DCP p. 18)
      count = n;
      break;
    }
    case 2: {
      ackField(reply, f.descriptor, 0);
      BeWriter& w = reply.beginField(ahrs ? 0x80 : 0x81);
      w.u8(static_cast<std::uint8_t>(count));
      for (std::size_t i = 0; i < count; ++i) {
        w.u8(format[i].descriptor);
        w.u16(format[i].decimation);
      }
      return 0;
    }
    case 3: saved = format; saved_count = count; break;
    case 4: format = saved; count = saved_count; break;
    case 5: defaultFormat(ahrs); break;
    default: code = kNackParam;
  }
  ackField(reply, f.descriptor, code);
  return code;
}

std::uint8_t Gx3DeviceModel::handle3dm(const MipField& f, MipPacketBuilder& reply) {
  BeReader r(f.data);
  std::uint8_t code = 0;
  switch (f.descriptor) {
    case kCmdPollAhrs:
    case kCmdPollGps: {
      const bool ahrs = f.descriptor == kCmdPollAhrs;
      const std::uint8_t option = r.u8();
      const std::uint8_t n = r.u8();
      auto& poll = ahrs ? poll_ahrs_entries_ : poll_gps_entries_;
      std::array<FormatEntry, kMaxFormatEntries> raw{};
      if (!r.ok() || option > 1 || f.data.size() != 2u + 3u * n || !readEntries(r, n, raw)) {
        code = kNackParam;
        break;
      }
      const std::size_t stored = ahrs ? ahrs_count_ : gps_count_;
      const auto& format = ahrs ? ahrs_format_ : gps_format_;
      std::size_t count = n;
      for (std::size_t i = 0; i < n; ++i) poll[i] = FormatEntry{raw[i].descriptor, 1};
      if (n == 0) {  // the stored format (DCP p. 35)
        for (std::size_t i = 0; i < stored; ++i) poll[i] = FormatEntry{format[i].descriptor, 1};
        count = stored;
      }
      for (std::size_t i = 0; i < count; ++i) {
        if (!(ahrs ? isKnownAhrsField(poll[i].descriptor) : isKnownGpsField(poll[i].descriptor))) code = kNackParam;
      }
      if (code != 0) break;
      (ahrs ? poll_ahrs_count_ : poll_gps_count_) = count;
      (ahrs ? poll_ahrs_ : poll_gps_) = true;
      if (option == 1) suppress_ack_ = true;
      break;
    }
    case kCmdAhrsBaseRate:
    case kCmdGpsBaseRate: {
      const bool ahrs = f.descriptor == kCmdAhrsBaseRate;
      ackField(reply, f.descriptor, 0);
      reply.beginField(ahrs ? 0x83 : 0x84).u16(ahrs ? identity_.ahrs_base_rate_hz : identity_.gps_base_rate_hz);
      return 0;
    }
    case kCmdAhrsMessageFormat: return handleFormat(true, f, reply);
    case kCmdGpsMessageFormat: return handleFormat(false, f, reply);
    case kCmdStreamControl: {
      const std::uint8_t function = r.u8();
      const std::uint8_t device = r.u8();
      if (!r.ok() || (device != 1 && device != 2)) {
        code = kNackParam;
        break;
      }
      bool& on = device == 1 ? ahrs_on_ : gps_on_;
      if (function == 1) {
        const std::uint8_t enable = r.u8();
        if (!r.ok() || enable > 1) {
          code = kNackParam;
          break;
        }
        on = enable == 1;
      } else if (function == 2) {
        ackField(reply, f.descriptor, 0);
        BeWriter& w = reply.beginField(0x85);
        w.u8(device);
        w.u8(on ? 1 : 0);
        return 0;
      } else if (function < 3 || function > 5) {
        code = kNackParam;
      }
      break;
    }
    case kCmdStartupSettings: {
      const std::uint8_t function = r.u8();
      if (!r.ok() || function < 3 || function > 5) code = kNackParam;
      break;
    }
    case kCmdGpsDynamicsMode: {
      const std::uint8_t function = r.u8();
      if (function == 2) {
        ackField(reply, f.descriptor, 0);
        reply.beginField(0x92).u8(gps_dynamics_);
        return 0;
      }
      const std::uint8_t mode = r.u8();
      if (!r.ok() || function != 1 || mode == 1 || mode > 8) {
        code = kNackParam;
        break;
      }
      gps_dynamics_ = mode;
      break;
    }
    case kCmdSignalConditioning: {
      const std::uint8_t function = r.u8();
      if (function == 2) {
        ackField(reply, f.descriptor, 0);
        writeSignalConditioning(reply.beginField(0x86), signal_);
        return 0;
      }
      const SignalConditioning s = readSignalConditioning(r);
      if (!r.ok() || function != 1 || s.orientation_decimation < 1 || s.orientation_decimation > 1000 ||
          s.accel_gyro_filter_width < 1 || s.accel_gyro_filter_width > 32) {
        code = kNackParam;
        break;
      }
      signal_ = s;
      break;
    }
    case kCmdAhrsTimestamp: {
      const std::uint8_t function = r.u8();
      const std::uint8_t field = r.u8();
      if (!r.ok() || (field != 1 && field != 2)) {
        code = kNackParam;
        break;
      }
      if (function == 2) {
        ackField(reply, f.descriptor, 0);
        BeWriter& w = reply.beginField(0x93);
        w.u8(field);
        w.u32(field == 1 ? tick_offset_ : 0);
        return 0;
      }
      const std::uint32_t value = r.u32();
      if (!r.ok() || function != 1) {
        code = kNackParam;
        break;
      }
      if (field == 1) tick_offset_ = value;  // the counter restarts from `value` now (approximately)
      break;
    }
    case kCmdUartBaud: {
      const std::uint8_t function = r.u8();
      if (function == 2) {
        ackField(reply, f.descriptor, 0);
        reply.beginField(0x87).u32(baud_);
        return 0;
      }
      const std::uint32_t b = r.u32();
      bool valid = false;
      for (std::uint32_t k : kBauds) valid = valid || k == b;
      if (!r.ok() || function != 1 || !valid) {
        code = kNackParam;
        break;
      }
      baud_ = b;
      pending_baud_ = b;  // ACKed at the old rate; the port switches after (docs/mip-protocol.md §3)
      break;
    }
    case kCmdDeviceStatus: {
      const std::uint16_t model = r.u16();
      const std::uint8_t selector = r.u8();
      if (!r.ok() || model != 0x1851 || (selector != 1 && selector != 2)) {
        code = kNackParam;
        break;
      }
      ackField(reply, f.descriptor, 0);
      BeWriter& w = reply.beginField(0x90);
      w.u16(model);
      w.u8(selector);
      if (selector == 1) {
        w.u8(1);  // standard MIP
        w.u8(1);  // serial
        w.u32(0);
        w.u16(0);
        w.u32(baud_);
      } else {
        for (int i = 0; i < 102; ++i) w.u8(0);  // diagnostic counters: all zero here
      }
      return 0;
    }
    default: code = kNackUnknown;
  }
  ackField(reply, f.descriptor, code);
  return code;
}

}  // namespace irbnav::drivers::gx3
