#include "microsteer/amplifier/AmplifierEvent.h"

namespace microsteer::amplifier {

const char* toString(AmplifierEventKind kind) {
    switch (kind) {
        case AmplifierEventKind::Connected:
            return "connected";
        case AmplifierEventKind::Armed:
            return "armed";
        case AmplifierEventKind::Disarmed:
            return "disarmed";
        case AmplifierEventKind::WatchdogZeroed:
            return "watchdog zeroed";
        case AmplifierEventKind::Fault:
            return "fault";
        case AmplifierEventKind::Energised:
            return "energised";
        case AmplifierEventKind::Zeroed:
            return "zeroed";
        case AmplifierEventKind::Waveform:
            return "waveform";
        case AmplifierEventKind::Refused:
            return "refused";
        case AmplifierEventKind::Monitor:
            return "monitor";
    }
    return "?";
}

}  // namespace microsteer::amplifier
