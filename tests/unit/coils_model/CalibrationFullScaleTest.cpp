// The SerialTransfer firmware's full scale read from a calibration file: one number or six,
// absent is fine, anything not positive and finite is refused with the file, key and coil.
#include <gtest/gtest.h>

#include "microsteer/coils/CalibrationFullScale.h"

namespace microsteer::coils {
namespace {

TEST(CalibrationFullScale, AbsentIsNoneAndOneOrSixNumbersAreRead) {
    const auto none = fullScaleFromCalibrationJson(R"({"matrix_mT_per_A": []})", "cal.json");
    ASSERT_TRUE(none.ok());
    EXPECT_FALSE(none->has_value());
    const auto one = fullScaleFromCalibrationJson(R"({"full_scale_A": 3.5})", "cal.json");
    ASSERT_TRUE(one.ok());
    EXPECT_EQ(**one, (CoilCurrents_A{3.5, 3.5, 3.5, 3.5, 3.5, 3.5}));
    const auto six = fullScaleFromCalibrationJson(R"({"full_scale_A": [1, 2, 3, 4, 5, 6]})", "c");
    ASSERT_TRUE(six.ok());
    EXPECT_EQ(**six, (CoilCurrents_A{1, 2, 3, 4, 5, 6}));
}

TEST(CalibrationFullScale, NonsenseIsRefusedNamingTheFileKeyAndCoil) {
    for (const char* text :
         {R"({"full_scale_A": [1, 2, 0, 4, 5, 6]})", R"({"full_scale_A": [1, 2, -3, 4, 5, 6]})",
          R"({"full_scale_A": [1, 2, "x", 4, 5, 6]})"}) {
        const auto r = fullScaleFromCalibrationJson(text, "cal.json");
        ASSERT_FALSE(r.ok()) << text;
        EXPECT_NE(r.error().message.find("cal.json"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find("full_scale_A"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find("coil 2"), std::string::npos) << r.error().message;
    }
    EXPECT_FALSE(fullScaleFromCalibrationJson(R"({"full_scale_A": [1, 2]})", "c").ok());
    EXPECT_FALSE(fullScaleFromCalibrationJson(R"({"full_scale_A": -1})", "c").ok());
    EXPECT_FALSE(fullScaleFromCalibrationFile("/nonexistent/cal.json").ok());
}

}  // namespace
}  // namespace microsteer::coils
