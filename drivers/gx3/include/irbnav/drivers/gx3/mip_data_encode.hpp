#pragma once
/// @file
/// Encoding of AHRS (0x80) and GPS (0x81) data fields: the exact inverse of mip_ahrs_decode.hpp and
/// mip_gps_decode.hpp (layouts in docs/mip-protocol.md §2.4-2.5), used by the device model and tests.
/// Appends one field of descriptor `d` with the values of `v` to the builder; false for a descriptor the
/// decoders do not know (nothing is appended). Never allocates.

#include <cstdint>

#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_gps_decode.hpp"
#include "irbnav/drivers/gx3/mip_packet_builder.hpp"

namespace irbnav::drivers::gx3 {

bool encodeAhrsField(MipPacketBuilder& b, std::uint8_t d, const AhrsPacket& v);
bool encodeGpsField(MipPacketBuilder& b, std::uint8_t d, const GpsPacket& v);

}  // namespace irbnav::drivers::gx3
