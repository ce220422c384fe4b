#include <gtest/gtest.h>

#include <string_view>

#include "microsteer/coils/Crc.h"

namespace {

std::span<const std::uint8_t> bytesOf(std::string_view s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// The catalogued check values ("123456789") of both CRCs, as published in the CRC catalogue
// and recomputed with Python's binascii.crc_hqx(b"123456789", 0xFFFF).
TEST(Crc, Crc16CcittFalseMatchesTheStandardCheckValue) {
    EXPECT_EQ(microsteer::coils::crc16CcittFalse(bytesOf("123456789")), 0x29B1);
}

TEST(Crc, Crc16OfNothingIsTheInitialValue) {
    EXPECT_EQ(microsteer::coils::crc16CcittFalse({}), 0xFFFF);
}

TEST(Crc, Crc8Poly9BMatchesTheCrc8LteCheckValue) {
    EXPECT_EQ(microsteer::coils::crc8Poly9B(bytesOf("123456789")), 0xEA);
}

}  // namespace
