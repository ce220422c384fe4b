#include "microsteer/vision/TrackUpdate.h"

namespace microsteer::vision {

const char* toString(TrackStatus status) {
    switch (status) {
        case TrackStatus::NoSelection:
            return "no-selection";
        case TrackStatus::Tracking:
            return "tracking";
        case TrackStatus::Coasting:
            return "coasting";
        case TrackStatus::Lost:
            return "lost";
    }
    return "unknown";
}

const char* toString(LostReason reason) {
    switch (reason) {
        case LostReason::None:
            return "none";
        case LostReason::LeftView:
            return "left-view";
        case LostReason::Occluded:
            return "occluded";
        case LostReason::TooFaint:
            return "too-faint";
    }
    return "unknown";
}

}  // namespace microsteer::vision
