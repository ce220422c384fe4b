#pragma once
// The one way the pipeline, the CLI and the GUI open a real or emulated amplifier:
//   AmplifierSpec spec;  spec.device = "tty:/dev/ttyACM0";     // or "usb:2341:0043[:SERIAL]"
//   spec.protocol = WireProtocol::V1;                          // or SerialTransfer
//   spec.baud = 0;                                             // 0: protocol default
//   auto driver = openAmplifier(spec);  // connected (handshake done) or an Error naming it

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "microsteer/coils/AmplifierDriver.h"

namespace microsteer::coils {

inline constexpr std::uint32_t kDefaultV1Baud = 115200;

struct AmplifierSpec {
    std::string device;  // "tty:PATH" or "usb:VID:PID[:serial]"
    WireProtocol protocol{WireProtocol::V1};
    std::uint32_t baud{0};  // 0: v1 115200, serialtransfer 500000, serialtransfer-main2 115200
    // Unset: the firmware's own (Layout::standard() for serialtransfer, main2() for main2).
    std::optional<serialtransfer::Layout> layout;
    AmplifierDriverOptions options{};
    std::chrono::milliseconds connect_timeout{3000};

    // From the CLI/GUI strings: --coils DEVICE --protocol v1|serialtransfer|serialtransfer-main2
    // --baud N
    // [--layout a,b,c]. Empty protocol/layout strings and baud 0 mean the defaults.
    static Result<AmplifierSpec> fromStrings(const std::string& device, const std::string& protocol,
                                             std::uint32_t baud, const std::string& layout = {});
};

std::uint32_t effectiveBaud(const AmplifierSpec& spec);
serialtransfer::Layout effectiveLayout(const AmplifierSpec& spec);

Result<std::unique_ptr<AmplifierDriver>> openAmplifierDriver(const AmplifierSpec& spec);
Result<std::unique_ptr<CoilDriver>> openAmplifier(const AmplifierSpec& spec);

}  // namespace microsteer::coils
