// Datagram sockets for the fix link and the solution stream (datagram_socket.hpp).
#include "irbnav/platform/posix/datagram_socket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <ctime>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace irbnav::platform::posix {

namespace {

struct SocketAddress {
  sockaddr_storage storage{};
  socklen_t length = 0;
  int family = AF_UNSPEC;
  bool loopback = false;
};

std::string errnoText(const std::string& what) { return what + ": " + std::strerror(errno); }

bool resolve(const DatagramEndpoint& e, SocketAddress& out, std::string& error) {
  if (e.unix_domain) {
    sockaddr_un un{};
    if (e.path.empty() || e.path.size() >= sizeof un.sun_path) {
      error = "unix:" + e.path + ": the path must be 1-" + std::to_string(sizeof un.sun_path - 1) + " characters";
      return false;
    }
    un.sun_family = AF_UNIX;
    std::memcpy(un.sun_path, e.path.c_str(), e.path.size() + 1);
    std::memcpy(&out.storage, &un, sizeof un);
    out.length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + e.path.size() + 1);
    out.family = AF_UNIX;
    out.loopback = true;
    return true;
  }
  in_addr v4{};
  in6_addr v6{};
  if (inet_pton(AF_INET, e.host.c_str(), &v4) == 1) {
    sockaddr_in in{};
    in.sin_family = AF_INET;
    in.sin_port = htons(e.port);
    in.sin_addr = v4;
    std::memcpy(&out.storage, &in, sizeof in);
    out.length = sizeof in;
    out.family = AF_INET;
    out.loopback = (ntohl(v4.s_addr) >> 24) == 127;
    return true;
  }
  if (inet_pton(AF_INET6, e.host.c_str(), &v6) == 1) {
    sockaddr_in6 in{};
    in.sin6_family = AF_INET6;
    in.sin6_port = htons(e.port);
    in.sin6_addr = v6;
    std::memcpy(&out.storage, &in, sizeof in);
    out.length = sizeof in;
    out.family = AF_INET6;
    out.loopback = IN6_IS_ADDR_LOOPBACK(&v6);
    return true;
  }
  error = "'" + e.host + "': expected a numeric IPv4 or IPv6 address (no name lookup)";
  return false;
}

// A Unix socket file left by a crashed run is stale when nobody is bound to it; any other file stays.
bool clearStaleUnixSocket(const std::string& path, std::string& error) {
  struct stat st{};
  if (lstat(path.c_str(), &st) != 0) return errno == ENOENT ? true : (error = errnoText(path), false);
  if (!S_ISSOCK(st.st_mode)) {
    error = path + ": exists and is not a socket (refusing to replace it)";
    return false;
  }
  const int probe = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un un{};
  un.sun_family = AF_UNIX;
  std::memcpy(un.sun_path, path.c_str(), path.size() + 1);
  const bool live = probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&un), sizeof un) == 0;
  const int connect_errno = errno;
  if (probe >= 0) ::close(probe);
  if (live) {
    error = path + ": another process is bound to this socket";
    return false;
  }
  if (connect_errno != ECONNREFUSED) {
    errno = connect_errno;
    error = errnoText(path);
    return false;
  }
  if (unlink(path.c_str()) != 0) {
    error = errnoText("removing the stale socket " + path);
    return false;
  }
  return true;
}

}  // namespace

std::string DatagramEndpoint::text() const {
  if (unix_domain) return "unix:" + path;
  const bool v6 = host.find(':') != std::string::npos;
  return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

bool parseDatagramEndpoint(const std::string& spec, DatagramEndpoint& out, std::string& error) {
  out = DatagramEndpoint{};
  if (spec.rfind("unix:", 0) == 0) {
    out.unix_domain = true;
    out.path = spec.substr(5);
    if (out.path.empty()) {
      error = "'" + spec + "': expected unix:PATH";
      return false;
    }
    return true;
  }
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size()) {
    error = "'" + spec + "': expected HOST:PORT (e.g. 127.0.0.1:5600, [::1]:5600) or unix:PATH";
    return false;
  }
  std::string host = spec.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string port = spec.substr(colon + 1);
  unsigned long p = 0;
  for (char c : port) {
    if (c < '0' || c > '9' || p > 65535) {
      error = "'" + spec + "': the port must be a number 0-65535";
      return false;
    }
    p = p * 10 + static_cast<unsigned long>(c - '0');
  }
  if (p > 65535) {
    error = "'" + spec + "': the port must be a number 0-65535";
    return false;
  }
  out.host = host;
  out.port = static_cast<std::uint16_t>(p);
  SocketAddress check;
  return resolve(out, check, error);
}

DatagramSocket::~DatagramSocket() { close(); }

void DatagramSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!unlink_path_.empty()) unlink(unlink_path_.c_str());
  unlink_path_.clear();
}

bool DatagramSocket::bind(const DatagramEndpoint& at, bool allow_remote, std::string& error) {
  close();
  SocketAddress a;
  if (!resolve(at, a, error)) return false;
  if (!a.loopback && !allow_remote) {
    error = at.text() + ": not a loopback address; fixes from the network are accepted only when asked "
                        "(--allow-remote)";
    return false;
  }
  if (at.unix_domain && !clearStaleUnixSocket(at.path, error)) return false;
  fd_ = socket(a.family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = errnoText("socket");
    return false;
  }
  // A Unix socket is created 0600: only this user may send to it (umask is process-wide: restored at once).
  const mode_t old_mask = at.unix_domain ? umask(0177) : 0;
  const int rc = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a.storage), a.length);
  const int bind_errno = errno;
  if (at.unix_domain) umask(old_mask);
  if (rc != 0) {
    errno = bind_errno;
    error = errnoText("binding " + at.text());
    close();
    return false;
  }
  if (at.unix_domain) unlink_path_ = at.path;
  return true;
}

bool DatagramSocket::connect(const DatagramEndpoint& to, std::string& error) {
  close();
  SocketAddress a;
  if (!resolve(to, a, error)) return false;
  fd_ = socket(a.family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&a.storage), a.length) != 0) {
    error = errnoText("connecting to " + to.text());
    close();
    return false;
  }
  return true;
}

DatagramReceive DatagramSocket::receive(std::span<std::uint8_t> buffer) {
  DatagramReceive r;
  if (fd_ < 0) {
    r.status = DatagramReceive::Status::kError;
    error_ = "the socket is closed";
    return r;
  }
  const ssize_t n = recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return r;
    // A connected UDP socket reports an earlier send's ICMP "port unreachable" here: not fatal.
    if (errno == ECONNREFUSED) return r;
    r.status = DatagramReceive::Status::kError;
    error_ = errnoText("receive");
    return r;
  }
  r.status = DatagramReceive::Status::kDatagram;
  r.length = static_cast<std::size_t>(n);
  r.truncated = r.length > buffer.size();
  return r;
}

bool DatagramSocket::send(std::span<const std::uint8_t> datagram) {
  if (fd_ < 0) {
    error_ = "the socket is closed";
    return false;
  }
  const ssize_t n = ::send(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n != static_cast<ssize_t>(datagram.size())) {
    error_ = n < 0 ? errnoText("send") : "send: datagram cut short";
    return false;
  }
  return true;
}

std::uint16_t DatagramSocket::localPort() const {
  sockaddr_storage s{};
  socklen_t len = sizeof s;
  if (fd_ < 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&s), &len) != 0) return 0;
  if (s.ss_family == AF_INET) return ntohs(reinterpret_cast<const sockaddr_in*>(&s)->sin_port);
  if (s.ss_family == AF_INET6) return ntohs(reinterpret_cast<const sockaddr_in6*>(&s)->sin6_port);
  return 0;
}

int waitReadable(std::span<const int> fds, std::int64_t timeout_us) {
  constexpr std::size_t kMax = 8;
  pollfd p[kMax]{};
  const std::size_t n = fds.size() < kMax ? fds.size() : kMax;
  for (std::size_t i = 0; i < n; ++i) p[i] = pollfd{fds[i], POLLIN, 0};
  const std::int64_t us = timeout_us < 0 ? 0 : timeout_us;
  const timespec ts{static_cast<time_t>(us / 1'000'000), static_cast<long>(us % 1'000'000) * 1000};
  if (ppoll(p, n, &ts, nullptr) <= 0) return -1;
  for (std::size_t i = 0; i < n; ++i) {
    if ((p[i].revents & (POLLIN | POLLERR | POLLHUP)) != 0) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace irbnav::platform::posix
