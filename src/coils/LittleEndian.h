#pragma once
// Little-endian byte packing for the wire codecs (independent of the host's byte order).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace microsteer::coils::le {

inline void putU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xFF));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}
inline void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
        out.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
}
inline void putI32(std::vector<std::uint8_t>& out, std::int32_t v) {
    putU32(out, static_cast<std::uint32_t>(v));
}
inline void putF32(std::vector<std::uint8_t>& out, float v) {
    putU32(out, std::bit_cast<std::uint32_t>(v));
}
inline std::uint16_t getU16(std::span<const std::uint8_t> in, std::size_t at) {
    return static_cast<std::uint16_t>(in[at] | (in[at + 1] << 8));
}
inline std::uint32_t getU32(std::span<const std::uint8_t> in, std::size_t at) {
    return static_cast<std::uint32_t>(in[at]) | (static_cast<std::uint32_t>(in[at + 1]) << 8) |
           (static_cast<std::uint32_t>(in[at + 2]) << 16) |
           (static_cast<std::uint32_t>(in[at + 3]) << 24);
}
inline std::int32_t getI32(std::span<const std::uint8_t> in, std::size_t at) {
    return static_cast<std::int32_t>(getU32(in, at));
}
inline float getF32(std::span<const std::uint8_t> in, std::size_t at) {
    return std::bit_cast<float>(getU32(in, at));
}

}  // namespace microsteer::coils::le
