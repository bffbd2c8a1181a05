#pragma once
/// @file
/// MipPacketBuilder: builds one MIP packet (docs/mip-protocol.md §1; DCP pp. 11-14, 94-95) in a
/// fixed 261-byte buffer: header, fields `[len][descriptor][data]`, Fletcher checksum. Used for commands
/// (the device layer), replies and data (the emulator, tests). A payload over 255 bytes fails (ok() false),
/// never truncates silently. Owns its buffer; never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/drivers/gx3/mip_serialization.hpp"

namespace irbnav::drivers::gx3 {

/// A finished packet by value (commands are returned like this).
struct MipPacket {
  std::array<std::uint8_t, kMipMaxPacketSize> data{};
  std::size_t size = 0;  ///< 0 when building failed.
  std::span<const std::uint8_t> bytes() const { return {data.data(), size}; }
  bool ok() const { return size != 0; }
};

class MipPacketBuilder {
 public:
  explicit MipPacketBuilder(std::uint8_t descriptor_set);

  /// Starts a field and returns the writer of its data (valid until the next beginField or finish).
  BeWriter& beginField(std::uint8_t descriptor);
  /// Closes the last field, writes length and checksum. False if anything overflowed.
  bool finish();
  /// The finished packet (size 0 if finish failed or was not called).
  MipPacket packet() const;

 private:
  void closeField();

  std::array<std::uint8_t, kMipMaxPacketSize> buf_{};
  std::size_t pos_ = kMipHeaderSize;  // end of the closed fields
  std::size_t field_ = 0;             // start of the open field, 0 = none
  BeWriter writer_{std::span<std::uint8_t>()};
  bool ok_ = true;
  bool finished_ = false;
};

}  // namespace irbnav::drivers::gx3
