// Counts every global operator new while FieldCommander::command and zero() run: the loop
// thread must not allocate per iteration. A dedicated executable, because replacing operator
// new affects the whole program.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <new>

#include "microsteer/coils/FieldCommander.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n == 0 ? 1 : n))
        return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
    std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
    std::free(p);
}

namespace microsteer::coils {
namespace {

TEST(FieldCommanderAllocation, CommandAndZeroAllocateNothing) {
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5), CurrentLimits{},
                             CameraToCoilFrame(30.0, true));
    // Sanity: the counter sees allocations at all (else the test below could not fail).
    const long before_probe = g_allocations.load();
    // (an explicit call: a new-expression pair may be elided by the compiler)
    ::operator delete(::operator new(16));
    ASSERT_GT(g_allocations.load(), before_probe);

    const long before = g_allocations.load();
    double checksum = 0.0;
    for (int k = 0; k < 10000; ++k) {
        const double a = 0.001 * k;
        // Fields up to 5 mT: both within and beyond the 2 A limits.
        const CommandedCurrents c =
            commander.command(FieldVector_mT{5.0 * std::cos(a), 5.0 * std::sin(a), 0.5},
                              std::chrono::milliseconds(10));
        checksum += c.currents_A[0];
        if (k % 1000 == 999)
            checksum += commander.zero()[0];
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
    EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace microsteer::coils
