#include "microsteer/core/Result.h"

namespace microsteer {

const char* toString(ErrorCategory category) {
    switch (category) {
        case ErrorCategory::Transient: return "transient";
        case ErrorCategory::Timeout: return "timeout";
        case ErrorCategory::Disconnected: return "disconnected";
        case ErrorCategory::Protocol: return "protocol";
        case ErrorCategory::EndOfStream: return "end of stream";
        case ErrorCategory::InvalidArgument: return "invalid argument";
        case ErrorCategory::Fatal: return "fatal";
    }
    return "unknown";
}

}  // namespace microsteer
