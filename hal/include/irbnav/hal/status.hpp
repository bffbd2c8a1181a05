#pragma once
/// @file
/// Status codes returned across layer boundaries (no exceptions anywhere below tools/).

#include <cstdint>

namespace irbnav::hal {

enum class Status : std::uint8_t {
  kOk = 0,
  kPrimed,             ///< First sample stored; nothing integrated yet.
  kTimeNotIncreasing,  ///< Sample time is not after the state's time: sample ignored.
  kGap,                ///< Interval longer than the allowed gap: not integrated across (counted by caller).
  kInvalidSample,      ///< NaN/Inf field or an unknown sample kind: sample ignored.
  kTimeout,            ///< An I/O call returned for lack of data within its timeout.
  kDisconnected,       ///< The device or file went away.
  kIoError,            ///< Any other I/O failure.
  kBufferFull,         ///< A fixed-capacity container had no room.
  kUnsupported,        ///< The operation is not available on this implementation.
};

/// A short, stable, printable name ("ok", "gap", ...). Never null.
constexpr const char* statusName(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kPrimed: return "primed";
    case Status::kTimeNotIncreasing: return "time-not-increasing";
    case Status::kGap: return "gap";
    case Status::kInvalidSample: return "invalid-sample";
    case Status::kTimeout: return "timeout";
    case Status::kDisconnected: return "disconnected";
    case Status::kIoError: return "io-error";
    case Status::kBufferFull: return "buffer-full";
    case Status::kUnsupported: return "unsupported";
  }
  return "unknown";
}

}  // namespace irbnav::hal
