// CRC-32 (IEEE 802.3, reflected, the polynomial and result of zlib's
// crc32()): the checksum Mimic's own file formats end with (motor
// recordings, profiles), so a file damaged anywhere is refused on load. It
// detects every error burst of up to 32 bits, so any single changed byte.
// Not a MAC: it guards against damage, not against tampering.
//
// Thread-safety: a pure function (its table is built once, thread-safely).
#pragma once

#include <cstdint>
#include <string_view>

namespace mimic {

uint32_t Crc32(std::string_view bytes);

}  // namespace mimic
