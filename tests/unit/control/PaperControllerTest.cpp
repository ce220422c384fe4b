#include <gtest/gtest.h>

#include "microsteer/control/PaperController.h"

TEST(Placeholder, Builds) {
    EXPECT_EQ(microsteer::control::PaperController(5).window(), 5);
}
