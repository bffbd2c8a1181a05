#pragma once
// Bytes in tests: a C string's bytes, and bytes as lowercase hex (how the standards print digests and MACs).
// Test code.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>

namespace irbnav::test {

inline std::string hex(std::span<const std::uint8_t> b) {
  std::string s;
  char buf[3];
  for (std::uint8_t x : b) {
    std::snprintf(buf, sizeof buf, "%02x", x);
    s += buf;
  }
  return s;
}

inline std::span<const std::uint8_t> bytesOf(const char* text) {
  return {reinterpret_cast<const std::uint8_t*>(text), std::strlen(text)};
}

}  // namespace irbnav::test
