#pragma once
/// @file
/// SerialPort: hal::ByteStream and hal::BaudRateControl over libserialport (a UART, or a USB CDC-ACM virtual
/// COM port such as the GX3-35's /dev/ttyACM*), 8N1, no flow control (the GX3-35 UART has no handshake,
/// docs/mip-protocol.md §3).
///
/// read() waits with poll() on the port's descriptor for at most timeout_us and stamps t_rx_us with
/// hal::monotonicNow() as soon as bytes are available (the best host bound of the first byte's arrival).
/// Unplugging is detected (POLLHUP/POLLERR, EOF or EIO on read, the device node gone) and reported as
/// kDisconnected; reconnect() reopens the same path with the same settings, for a caller that retries.
/// Errors are kept as text in error(): the path, what failed, and what to do (permission: the dialout
/// group). Not thread-safe; owns the libserialport handle.

#include <cstdint>
#include <string>

#include "irbnav/hal/baud_rate_control.hpp"
#include "irbnav/hal/byte_stream.hpp"

struct sp_port;

namespace irbnav::platform::posix {

class SerialPort final : public hal::ByteStream, public hal::BaudRateControl {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  /// Opens `path` at `baud` 8N1. False with error() set ("<path>: does not exist", "permission denied", …).
  bool open(const std::string& path, std::uint32_t baud);
  /// Closes and reopens the last path and baud (after kDisconnected). False while the device is absent.
  bool reconnect();
  void close();
  bool isOpen() const { return port_ != nullptr; }

  hal::ReadResult read(std::span<std::uint8_t> dst, hal::DurationUs timeout_us) override;
  hal::Status write(std::span<const std::uint8_t> src) override;
  hal::Status setBaud(std::uint32_t baud) override;

  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  std::uint32_t baud() const { return baud_; }
  std::uint32_t disconnects() const { return disconnects_; }

 private:
  hal::Status lost(const std::string& why);

  sp_port* port_ = nullptr;
  int fd_ = -1;
  std::string path_;
  std::uint32_t baud_ = 0;
  std::string error_;
  std::uint32_t disconnects_ = 0;
};

}  // namespace irbnav::platform::posix
