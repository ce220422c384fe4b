#pragma once
// Access to the real microscopy frames of ../shared/data, through MICROSTEER_REAL_DATA.
// Tests that need them call MICROSTEER_REQUIRE_REAL_DATA(dir) and skip cleanly when unset.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace microsteer::test {

inline std::optional<std::filesystem::path> realDataDir() {
    const char* dir = std::getenv("MICROSTEER_REAL_DATA");
    if (!dir || !*dir) return std::nullopt;
    return std::filesystem::path(dir);
}

}  // namespace microsteer::test

#define MICROSTEER_REQUIRE_REAL_DATA(var)                                         \
    const auto var##_optional = ::microsteer::test::realDataDir();                \
    if (!var##_optional) GTEST_SKIP() << "MICROSTEER_REAL_DATA is not set";       \
    const std::filesystem::path var = *var##_optional;                            \
    if (!std::filesystem::is_directory(var))                                      \
        GTEST_FAIL() << "MICROSTEER_REAL_DATA=" << var << " is not a directory"
