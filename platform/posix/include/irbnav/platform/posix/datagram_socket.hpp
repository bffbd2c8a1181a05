#pragma once
/// @file
/// DatagramSocket: a non-blocking datagram endpoint, UDP (IPv4 or IPv6) or a Unix-domain socket, for the
/// fix link and the solution stream (docs/live.md).
///
/// Endpoints are written `HOST:PORT` (`127.0.0.1:5600`, `[::1]:5600`) or `unix:PATH`. Hosts are numeric
/// addresses only (no name lookup: nothing on the rig waits for DNS). A receiving socket binds to a loopback
/// address unless the caller allows others (`irbnav run --fix-listen ADDR --allow-remote`); a Unix socket is
/// created with mode 0600 (only this user may send), a stale one left by a crash is replaced, and any other
/// file at the path is refused; the path is removed again on close.
/// receive() never blocks: one datagram or none. A datagram longer than the buffer is reported with its
/// true length and `truncated` (MSG_TRUNC), so the caller counts it (the fix link: bad-length) instead of
/// parsing a prefix. Owns its descriptor; not thread-safe. Allocates only in bind/connect.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace irbnav::platform::posix {

struct DatagramEndpoint {
  bool unix_domain = false;
  std::string host;         ///< Numeric address (UDP).
  std::uint16_t port = 0;   ///< UDP port (0 when binding: any free one).
  std::string path;         ///< Unix socket path.
  std::string text() const; ///< As written: HOST:PORT or unix:PATH.
};

/// Parses `HOST:PORT`, `[V6]:PORT` or `unix:PATH`. False with an error naming what was expected.
bool parseDatagramEndpoint(const std::string& spec, DatagramEndpoint& out, std::string& error);

struct DatagramReceive {
  enum class Status : std::uint8_t { kDatagram, kNone, kError } status = Status::kNone;
  std::size_t length = 0;   ///< The datagram's true length (may exceed the buffer).
  bool truncated = false;   ///< Longer than the buffer: only its first bytes were kept.
};

class DatagramSocket {
 public:
  DatagramSocket() = default;
  DatagramSocket(const DatagramSocket&) = delete;
  DatagramSocket& operator=(const DatagramSocket&) = delete;
  ~DatagramSocket();

  /// Receiving end. A non-loopback UDP address is refused unless allow_remote.
  bool bind(const DatagramEndpoint& at, bool allow_remote, std::string& error);
  /// Sending end, to one peer.
  bool connect(const DatagramEndpoint& to, std::string& error);
  void close();
  bool isOpen() const { return fd_ >= 0; }

  DatagramReceive receive(std::span<std::uint8_t> buffer);
  /// Sends one datagram. False with error() set (e.g. nobody listening on a Unix path: the stream is lossy).
  bool send(std::span<const std::uint8_t> datagram);

  /// The bound UDP port (after binding port 0).
  std::uint16_t localPort() const;
  int fd() const { return fd_; }
  const std::string& error() const { return error_; }

 private:
  int fd_ = -1;
  std::string unlink_path_;
  std::string error_;
};

/// Waits until one of `fds` (at most 8) is readable or timeout_us passes (ppoll(2), µs resolution).
/// Returns the index of the first readable one, or -1 (timeout, or EINTR: a signal to look at).
int waitReadable(std::span<const int> fds, std::int64_t timeout_us);

}  // namespace irbnav::platform::posix
