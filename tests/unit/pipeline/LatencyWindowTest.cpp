#include "microsteer/pipeline/LatencyWindow.h"

#include <gtest/gtest.h>

namespace microsteer::pipeline {
namespace {

TEST(LatencyWindow, MedianAndP99OfKnownSamples) {
    LatencyWindow w;
    EXPECT_EQ(w.quantile(0.5), 0.0);
    for (int i = 1; i <= 100; ++i)
        w.add(static_cast<double>(i));
    EXPECT_NEAR(w.quantile(0.5), 50.5, 0.6);
    EXPECT_NEAR(w.quantile(0.99), 99.0, 1.0);
}

TEST(LatencyWindow, KeepsOnlyTheNewestSamples) {
    LatencyWindow w;
    for (std::size_t i = 0; i < LatencyWindow::kCapacity; ++i)
        w.add(1000.0);
    for (std::size_t i = 0; i < LatencyWindow::kCapacity; ++i)
        w.add(1.0);
    EXPECT_EQ(w.count(), LatencyWindow::kCapacity);
    EXPECT_EQ(w.quantile(0.99), 1.0);
}

}  // namespace
}  // namespace microsteer::pipeline
