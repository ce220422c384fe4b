#pragma once
// Replaces the global operator new with one that counts, for the tests that prove a path does
// not allocate per frame. Include it from exactly one file of a dedicated test executable:
// replacing operator new affects the whole program. GCC under the sanitizers needs
// -Wno-mismatched-new-delete for it (the malloc/free pair is intended).

#include <atomic>
#include <cstdlib>
#include <new>

namespace microsteer::test {
inline std::atomic<long> g_operator_new_calls{0};

// Calls of operator new since the program started; compare two readings around the code.
inline long allocationsSoFar() {
    return g_operator_new_calls.load(std::memory_order_relaxed);
}
}  // namespace microsteer::test

void* operator new(std::size_t n) {
    microsteer::test::g_operator_new_calls.fetch_add(1, std::memory_order_relaxed);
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
