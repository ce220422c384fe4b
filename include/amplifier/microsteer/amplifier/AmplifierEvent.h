#pragma once
// A state change of the amplifier, for its log (the emulator prints each one with its time).

#include <chrono>
#include <string>

namespace microsteer::amplifier {

enum class AmplifierEventKind {
    Connected,
    Armed,
    Disarmed,
    WatchdogZeroed,
    Fault,
    Energised,
    Zeroed,
    Waveform,  // a SET_WAVEFORM accepted, or the waveform stopped
    Refused,   // a command refused (NACK)
    Monitor,   // asked for: SerialTransfer slots that changed, the coil outputs
};

const char* toString(AmplifierEventKind kind);

struct AmplifierEvent {
    std::chrono::microseconds at{0};  // the amplifier's own clock
    AmplifierEventKind kind{AmplifierEventKind::Connected};
    std::string text;
};

}  // namespace microsteer::amplifier
