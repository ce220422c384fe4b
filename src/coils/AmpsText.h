#pragma once
// A current in words for the driver's messages ("1.250 A"). Private to the coils library.

#include <array>
#include <cstdio>
#include <string>

namespace microsteer::coils {

inline std::string formatAmps(double a) {
    std::array<char, 32> buf{};
    std::snprintf(buf.data(), buf.size(), "%.3f A", a);
    return buf.data();
}

}  // namespace microsteer::coils
