// A host that connects to an amplifier, arms it and streams currents at 100 Hz until it is
// killed: the integration test kills it with SIGKILL to prove the amplifier's own watchdog.
// usage: microsteer-coils-pty-host DEVICE PROTOCOL

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "microsteer/coils/OpenAmplifier.h"

int main(int argc, char** argv) {
    using namespace microsteer;
    if (argc != 3) {
        std::fprintf(stderr, "usage: microsteer-coils-pty-host DEVICE v1|serialtransfer\n");
        return 2;
    }
    auto spec = coils::AmplifierSpec::fromStrings(argv[1], argv[2], 0);
    if (!spec.ok()) {
        std::fprintf(stderr, "%s\n", spec.error().message.c_str());
        return 2;
    }
    auto driver = coils::openAmplifier(*spec);
    if (!driver.ok()) {
        std::fprintf(stderr, "%s\n", driver.error().message.c_str());
        return 1;
    }
    if (auto a = (*driver)->arm(); !a.ok()) {
        std::fprintf(stderr, "%s\n", a.error().message.c_str());
        return 1;
    }
    std::printf("streaming\n");
    std::fflush(stdout);
    for (int k = 0;; ++k) {
        const double i = 1.0 + 0.2 * std::sin(k * 0.05);
        (void)(*driver)->apply({i, -i, 0.5, -0.5, 0.0, 0.0});
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}
