// HMAC-SHA256 over nettle, and the fix key file (hmac_sha256_authenticator.hpp).
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"

#include <fcntl.h>
#include <nettle/hmac.h>
#include <nettle/memops.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

namespace irbnav::platform::posix {

struct HmacSha256Authenticator::Keyed {
  hmac_sha256_ctx ctx;
};

namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool loadFixKeyFile(const std::string& path, FixKey& key, std::string& err) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    err = "fix key file " + path + ": " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    err = "fix key file " + path + ": not a regular file";
    return false;
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    err = "fix key file " + path + ": its group or others may access it (mode " + mode +
          "); only its owner may: chmod 600 " + path;
    return false;
  }
  if (st.st_uid != ::geteuid()) {
    ::close(fd);
    err = "fix key file " + path + ": owned by uid " + std::to_string(st.st_uid) + ", not by this user";
    return false;
  }
  // Room for the longest key, its line end and a few bytes more, so that a longer file is seen as one.
  char text[2 * kFixKeyMaxBytes + 8];
  std::size_t len = 0;
  while (len < sizeof text) {
    const ssize_t n = ::read(fd, text + len, sizeof text - len);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      err = "fix key file " + path + ": " + std::strerror(e);
      return false;
    }
    if (n == 0) break;
    len += static_cast<std::size_t>(n);
  }
  ::close(fd);
  while (len > 0 && (text[len - 1] == '\n' || text[len - 1] == '\r')) --len;
  // Every length is checked after the line end is stripped, and before a byte is written into the key.
  if (len > 2 * kFixKeyMaxBytes) {
    err = "fix key file " + path + ": longer than " + std::to_string(2 * kFixKeyMaxBytes) + " hex digits";
    return false;
  }
  if (len % 2 != 0 || len < 2 * kFixKeyMinBytes) {
    err = "fix key file " + path + ": expected " + std::to_string(2 * kFixKeyMinBytes) + "-" +
          std::to_string(2 * kFixKeyMaxBytes) + " hex digits (an even count), found " + std::to_string(len) +
          " characters";
    return false;
  }
  FixKey k;
  for (std::size_t i = 0; i < len; i += 2) {
    const int hi = hexValue(text[i]);
    const int lo = hexValue(text[i + 1]);
    if (hi < 0 || lo < 0) {
      err = "fix key file " + path + ": character " + std::to_string(hi < 0 ? i + 1 : i + 2) +
            " is not a hex digit";
      return false;
    }
    k.bytes[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  k.size = len / 2;
  key = k;
  return true;
}

HmacSha256Authenticator::HmacSha256Authenticator(const FixKey& key) {
  static_assert(sizeof(Keyed) <= sizeof(keyed_) && alignof(Keyed) <= 16, "grow keyed_");
  Keyed* k = new (keyed_.data()) Keyed;
  hmac_sha256_set_key(&k->ctx, key.size, key.bytes.data());
}

HmacSha256Authenticator::~HmacSha256Authenticator() {
  Keyed* k = std::launder(reinterpret_cast<Keyed*>(keyed_.data()));
  k->~Keyed();
  std::memset(keyed_.data(), 0, keyed_.size());  // the keyed state is key material
}

void HmacSha256Authenticator::mac(std::span<const std::uint8_t> message, std::span<std::uint8_t, 32> out) const {
  // A copy of the keyed context per message: the shared one stays untouched, so const calls may overlap.
  Keyed k = *std::launder(reinterpret_cast<const Keyed*>(keyed_.data()));
  hmac_sha256_update(&k.ctx, message.size(), message.data());
  hmac_sha256_digest(&k.ctx, out.size(), out.data());
}

void HmacSha256Authenticator::sign(std::span<const std::uint8_t> message, std::span<std::uint8_t, kTagBytes> tag) const {
  std::array<std::uint8_t, 32> full{};
  mac(message, full);
  std::memcpy(tag.data(), full.data(), kTagBytes);
}

bool HmacSha256Authenticator::verify(std::span<const std::uint8_t> message,
                                     std::span<const std::uint8_t, kTagBytes> tag) const {
  std::array<std::uint8_t, 32> full{};
  mac(message, full);
  return memeql_sec(full.data(), tag.data(), kTagBytes) != 0;
}

}  // namespace irbnav::platform::posix
