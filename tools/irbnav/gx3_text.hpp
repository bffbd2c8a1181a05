#pragma once
// Text shared by the GX3-35 commands: how results of the driver are worded for the user.
#include <string>

#include <fmt/core.h>

#include "irbnav/drivers/gx3/gx3_device.hpp"

namespace irbnav::tools {

/// "1.1.02" from the device's decimal version number (docs/mip-protocol.md §2.1).
inline std::string firmwareText(std::uint16_t v) {
  return fmt::format("{}.{}.{:02}", v / 1000, (v % 1000) / 100, v % 100);
}

/// One line on a failed command: what, how, and what to try.
inline std::string commandFailureText(const drivers::gx3::CommandResult& r, const std::string& port, std::uint32_t baud) {
  using drivers::gx3::CommandOutcome;
  switch (r.outcome) {
    case CommandOutcome::kNack:
      return fmt::format("command 0x{:02X} 0x{:02X} refused by the device: NACK 0x{:02X} ({})", r.set, r.command,
                         r.nack_code, drivers::gx3::mipAckCodeName(r.nack_code));
    case CommandOutcome::kTimeout:
      return fmt::format("no reply to command 0x{:02X} 0x{:02X} from {} at {} baud after {} attempts (is it a "
                         "GX3-35, powered, at this baud rate? the factory default is 115200)",
                         r.set, r.command, port, baud, r.attempts);
    case CommandOutcome::kLinkError:
      return fmt::format("{}: the link failed during command 0x{:02X} 0x{:02X} ({})", port, r.set, r.command,
                         hal::statusName(r.link_status));
    default: return fmt::format("command 0x{:02X} 0x{:02X} could not be encoded", r.set, r.command);
  }
}

inline std::string bringUpFailureText(const drivers::gx3::BringUpResult& b, const std::string& port, std::uint32_t baud) {
  using drivers::gx3::BringUpError;
  switch (b.error) {
    case BringUpError::kCommandFailed:
      return fmt::format("bring-up failed at '{}': {}", drivers::gx3::bringUpStepName(b.step),
                         commandFailureText(b.command, port, baud));
    case BringUpError::kWrongModel:
      return fmt::format("{}: the device is '{}' model number '{}', not a 3DM-GX3-35 (model number 6225-…)", port,
                         b.device_info.model_name.data(), b.device_info.model_number.data());
    case BringUpError::kUnsupportedRate:
      return fmt::format("the requested rate does not divide the device's base rate (AHRS {} Hz, GPS {} Hz)",
                         b.ahrs_base_rate_hz, b.gps_base_rate_hz);
    case BringUpError::kBandwidth:
      return fmt::format("the format needs {} bytes/s but {} baud carries {} bytes/s (8N1) with a 10 % margin: lower "
                         "the rate, drop fields, or raise the baud (--baud 921600)",
                         b.load_bytes_per_s, baud, b.capacity_bytes_per_s);
    case BringUpError::kFormatMismatch: return "the AHRS format read back from the device differs from the one applied";
    default: return "ok";
  }
}

}  // namespace irbnav::tools
