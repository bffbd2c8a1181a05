#pragma once
// How the commands that stream from a GX3-35 (`capture`, `run`) start it, once and after a reconnect:
// with a rate, the bring-up of docs/mip-protocol.md §3 for that format; without, the device's stored
// format resumed. A failure is printed as "<who>: <what went wrong, and what to try>".
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "finite_range.hpp"
#include "gx3_text.hpp"

namespace irbnav::tools {

struct StreamSetup {
  std::uint16_t rate_hz = 0;      ///< 0: keep the device's stored format (resume).
  std::uint16_t gps_rate_hz = 0;
  bool increments = false;
};

/// True when the device streams; on a bring-up, `identity` (if given) gets "device=<model> <number> serial …".
inline bool startStreaming(drivers::gx3::Gx3Device& dev, const StreamSetup& s, const std::string& port,
                           std::uint32_t baud, const char* who, std::string* identity = nullptr) {
  namespace gx3 = drivers::gx3;
  if (s.rate_hz == 0) {
    const gx3::CommandResult r = dev.command(gx3::encodeResume(), gx3::kCmdResume);
    if (!r.ok()) fmt::print(stderr, "{}: {}\n", who, commandFailureText(r, port, baud));
    return r.ok();
  }
  gx3::StreamRequest req;
  req.ahrs_rate_hz = s.rate_hz;
  req.gps_rate_hz = s.gps_rate_hz;
  req.increments = s.increments;
  req.baud = baud;
  const gx3::BringUpResult b = dev.bringUp(req);
  if (!b.ok()) {
    fmt::print(stderr, "{}: {}\n", who, bringUpFailureText(b, port, baud));
    return false;
  }
  if (identity != nullptr) {
    *identity = fmt::format("device={} {} serial {} firmware {}", b.device_info.model_name.data(),
                            b.device_info.model_number.data(), b.device_info.serial_number.data(),
                            firmwareText(b.device_info.firmware_version));
  }
  return true;
}

/// --port, --baud and --rate, worded the same for every streaming command. Returns --port.
inline CLI::Option* addStreamingPortOptions(CLI::App* cmd, std::string& port, std::uint32_t& baud,
                                            std::uint16_t& rate_hz, const char* port_help, bool required = true) {
  CLI::Option* p = cmd->add_option("--port", port, port_help)->required(required);
  cmd->add_option("--baud", baud, "Line rate")
      ->check(CLI::IsMember({9600, 19200, 115200, 230400, 460800, 921600}))
      ->capture_default_str();
  cmd->add_option("--rate", rate_hz, "AHRS rate to configure, Hz (divides 1000); omitted: keep the stored format")
      ->check(finiteRange(1, 1000));
  return p;
}

}  // namespace irbnav::tools
