// The fix link's and the solution stream's sockets (docs/live.md): endpoints parse or say what was
// expected; UDP binds to loopback unless told otherwise; a datagram longer than the buffer is reported
// with its true length; Unix sockets are owner-only, replace a stale socket, refuse any other file and a
// live one, and disappear when closed.
#include "irbnav/platform/posix/datagram_socket.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "CppUTest/TestHarness.h"

using irbnav::platform::posix::DatagramEndpoint;
using irbnav::platform::posix::DatagramReceive;
using irbnav::platform::posix::DatagramSocket;
using irbnav::platform::posix::parseDatagramEndpoint;
using irbnav::platform::posix::waitReadable;

namespace {

DatagramEndpoint endpoint(const std::string& spec) {
  DatagramEndpoint e;
  std::string err;
  CHECK_TRUE_TEXT(parseDatagramEndpoint(spec, e, err), err.c_str());
  return e;
}

std::string socketPath(const char* name) {
  return (std::filesystem::temp_directory_path() / ("irbnav-sock-" + std::to_string(::getpid()) + "-" + name)).string();
}

// Receives one datagram within 1 s.
DatagramReceive receiveOne(DatagramSocket& s, std::span<std::uint8_t> buf) {
  const int fds[] = {s.fd()};
  CHECK_EQUAL(0, waitReadable(fds, 1'000'000));
  return s.receive(buf);
}

}  // namespace

TEST_GROUP(DatagramSocket){};

TEST(DatagramSocket, EndpointsParseOrSayWhatWasExpected) {
  const DatagramEndpoint a = endpoint("127.0.0.1:5600");
  STRCMP_EQUAL("127.0.0.1", a.host.c_str());
  CHECK_EQUAL(5600, a.port);
  const DatagramEndpoint b = endpoint("[::1]:7000");
  STRCMP_EQUAL("::1", b.host.c_str());
  STRCMP_EQUAL("[::1]:7000", b.text().c_str());
  const DatagramEndpoint c = endpoint("unix:/run/irbnav/fix.sock");
  CHECK_TRUE(c.unix_domain);
  STRCMP_EQUAL("/run/irbnav/fix.sock", c.path.c_str());
  DatagramEndpoint e;
  std::string err;
  CHECK_FALSE(parseDatagramEndpoint("localhost:5600", e, err));  // no name lookup
  CHECK_TRUE(err.find("numeric") != std::string::npos);
  CHECK_FALSE(parseDatagramEndpoint("127.0.0.1", e, err));
  CHECK_TRUE(err.find("HOST:PORT") != std::string::npos);
  CHECK_FALSE(parseDatagramEndpoint("127.0.0.1:70000", e, err));
  CHECK_TRUE(err.find("0-65535") != std::string::npos);
  CHECK_FALSE(parseDatagramEndpoint("127.0.0.1:56x", e, err));
  CHECK_FALSE(parseDatagramEndpoint("unix:", e, err));
}

TEST(DatagramSocket, UdpOnLoopbackCarriesDatagramsAndReportsOversizedOnes) {
  DatagramSocket rx;
  std::string err;
  CHECK_TRUE_TEXT(rx.bind(endpoint("127.0.0.1:0"), false, err), err.c_str());
  const std::uint16_t port = rx.localPort();
  CHECK(port != 0);
  std::array<std::uint8_t, 64> buf{};
  CHECK(DatagramReceive::Status::kNone == rx.receive(buf).status);  // never blocks
  DatagramSocket tx;
  CHECK_TRUE_TEXT(tx.connect(endpoint("127.0.0.1:" + std::to_string(port)), err), err.c_str());
  std::array<std::uint8_t, 40> small{};
  small[0] = 0xAB;
  small[39] = 0xCD;
  CHECK_TRUE(tx.send(small));
  DatagramReceive r = receiveOne(rx, buf);
  CHECK(DatagramReceive::Status::kDatagram == r.status);
  CHECK_EQUAL(40u, r.length);
  CHECK_FALSE(r.truncated);
  CHECK_EQUAL(0xAB, buf[0]);
  CHECK_EQUAL(0xCD, buf[39]);
  std::array<std::uint8_t, 300> big{};
  CHECK_TRUE(tx.send(big));
  r = receiveOne(rx, buf);
  CHECK_EQUAL(300u, r.length);  // its true length, not the 64 kept
  CHECK_TRUE(r.truncated);
}

TEST(DatagramSocket, OnlyLoopbackUnlessAskedForMore) {
  DatagramSocket s;
  std::string err;
  CHECK_FALSE(s.bind(endpoint("0.0.0.0:0"), false, err));
  CHECK_TRUE(err.find("--allow-remote") != std::string::npos);
  CHECK_TRUE_TEXT(s.bind(endpoint("0.0.0.0:0"), true, err), err.c_str());
}

TEST(DatagramSocket, UnixSocketsAreOwnerOnlyReplaceStaleOnesAndRefuseOthers) {
  const std::string path = socketPath("fix");
  std::filesystem::remove(path);
  // A stale socket, as a crashed run leaves it: bound, then closed without removing the file.
  {
    const int fd = socket(AF_UNIX, SOCK_DGRAM, 0);
    sockaddr_un un{};
    un.sun_family = AF_UNIX;
    std::memcpy(un.sun_path, path.c_str(), path.size() + 1);
    CHECK_EQUAL(0, ::bind(fd, reinterpret_cast<sockaddr*>(&un), sizeof un));
    ::close(fd);
  }
  std::string err;
  {
    DatagramSocket rx;
    CHECK_TRUE_TEXT(rx.bind(endpoint("unix:" + path), false, err), err.c_str());
    struct stat st{};
    CHECK_EQUAL(0, stat(path.c_str(), &st));
    CHECK_EQUAL(0600, st.st_mode & 0777);
    DatagramSocket second;
    CHECK_FALSE(second.bind(endpoint("unix:" + path), false, err));  // a live one is not taken over
    CHECK_TRUE(err.find("another process") != std::string::npos);
    DatagramSocket tx;
    CHECK_TRUE_TEXT(tx.connect(endpoint("unix:" + path), err), err.c_str());
    std::array<std::uint8_t, 96> d{};
    d[5] = 7;
    CHECK_TRUE(tx.send(d));
    std::array<std::uint8_t, 128> buf{};
    const DatagramReceive r = receiveOne(rx, buf);
    CHECK_EQUAL(96u, r.length);
    CHECK_EQUAL(7, buf[5]);
  }
  CHECK_FALSE(std::filesystem::exists(path));  // removed on close
  { std::ofstream(path) << "not a socket\n"; }
  DatagramSocket rx;
  CHECK_FALSE(rx.bind(endpoint("unix:" + path), false, err));
  CHECK_TRUE(err.find("not a socket") != std::string::npos);
  CHECK_TRUE(std::filesystem::exists(path));  // left alone
  std::filesystem::remove(path);
}
