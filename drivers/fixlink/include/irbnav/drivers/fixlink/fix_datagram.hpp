#pragma once
/// @file
/// The fix link's datagram (docs/formats.md, "Fix datagrams"): one IRB fix from the cloud
/// client or the phone to the rig, 96 bytes, little-endian, authenticated by a tag over everything before it.
///
///   offset size  field
///   0      4     magic "IRBF"
///   4      1     version (1)
///   5      1     flags: bit 0 = the attitude fields are valid; every other bit must be 0
///   6      2     reserved, 0
///   8      8     sequence, u64: strictly increasing per sender (the replay window's key)
///   16     8     capture time, i64 µs, in the sender's clock (when the image was taken)
///   24     8     send time, i64 µs, in the sender's clock (when this datagram left: the clock-offset
///                estimate's observation, clock_offset_estimator.hpp)
///   32     24    position ENU, f64 × 3, m
///   56     16    attitude q_nb body→ENU, f32 × 4 (w, x, y, z)
///   72     4     position σ per axis, f32, m (0: unknown)
///   76     4     attitude σ per axis, f32, rad (0: unknown)
///   80     16    tag: MessageAuthenticator over bytes 0-79 (HMAC-SHA256, first 16 bytes)
///
/// decodeFixDatagram() checks, in this order: the length, the magic, the version, the flags and reserved
/// bits, the tag, then the values: every field in use finite, each σ ≥ 0, and the capture no later than
/// the send. Anything else is rejected with its reason and nothing is written. Never allocates, never throws.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/message_authenticator.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

inline constexpr std::size_t kFixDatagramBytes = 96;
inline constexpr std::size_t kFixDatagramSignedBytes = kFixDatagramBytes - hal::MessageAuthenticator::kTagBytes;
inline constexpr std::uint8_t kFixDatagramVersion = 1;
inline constexpr std::uint8_t kFixFlagAttitude = 0x01;

/// A fix as the sender states it (its clock, its sequence).
struct FixDatagram {
  std::uint64_t sequence = 0;
  hal::TimeUs t_capture_us = 0;              ///< Sender's clock: when the image was taken.
  hal::TimeUs t_send_us = 0;                 ///< Sender's clock: when the datagram was sent (≥ capture).
  std::array<double, 3> p_n_m{};             ///< ENU, m.
  bool has_attitude = false;
  std::array<float, 4> q_nb{1.0f, 0.0f, 0.0f, 0.0f};  ///< w, x, y, z; body → ENU.
  float sigma_pos_m = 0.0f;
  float sigma_att_rad = 0.0f;
};

enum class DatagramVerdict : std::uint8_t {
  kOk = 0,
  kBadLength,   ///< Not exactly kFixDatagramBytes.
  kBadMagic,
  kBadVersion,
  kBadFlags,    ///< Unknown flag bits or nonzero reserved bytes.
  kBadTag,      ///< Authentication failed: forged, corrupted, or another key.
  kBadValue,    ///< A field in use is NaN or infinite, a σ is negative, or the capture follows the send.
};

const char* datagramVerdictName(DatagramVerdict v);

/// Encodes and signs `fix` into `out`.
void encodeFixDatagram(const FixDatagram& fix, const hal::MessageAuthenticator& auth,
                       std::span<std::uint8_t, kFixDatagramBytes> out);

/// Decodes and verifies `bytes`; `out` is written only for kOk.
DatagramVerdict decodeFixDatagram(std::span<const std::uint8_t> bytes, const hal::MessageAuthenticator& auth,
                                  FixDatagram& out);

}  // namespace irbnav::drivers::fixlink
