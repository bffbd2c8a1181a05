#pragma once
/// @file
/// Little-endian field access for the rig's link records (the fix datagram, the solution record:
/// docs/formats.md): unsigned integers byte by byte, floats through their IEEE-754 bit pattern, so the
/// bytes are the same on any host. Never allocates.
#include <cstdint>
#include <cstring>

namespace irbnav::drivers::fixlink {

inline void putU64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void putU32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint64_t getU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}
inline std::uint32_t getU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
inline void putF64(std::uint8_t* p, double x) {
  std::uint64_t v = 0;
  std::memcpy(&v, &x, sizeof v);
  putU64(p, v);
}
inline void putF32(std::uint8_t* p, float x) {
  std::uint32_t v = 0;
  std::memcpy(&v, &x, sizeof v);
  putU32(p, v);
}
inline double getF64(const std::uint8_t* p) {
  const std::uint64_t v = getU64(p);
  double x = 0.0;
  std::memcpy(&x, &v, sizeof x);
  return x;
}
inline float getF32(const std::uint8_t* p) {
  const std::uint32_t v = getU32(p);
  float x = 0.0f;
  std::memcpy(&x, &v, sizeof x);
  return x;
}

}  // namespace irbnav::drivers::fixlink
