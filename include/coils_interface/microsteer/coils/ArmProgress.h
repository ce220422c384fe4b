#pragma once
// Where the newest arm request of a CoilDriver stands (CoilDriver::requestArm, armProgress).
// An amplifier confirms ARM over its wire, which can take a second; the loop thread asks for
// arming and goes on steering with the field off, looking at the progress once a frame.

#include <utility>

#include "microsteer/core/Result.h"

namespace microsteer::coils {

enum class ArmState : unsigned char {
    None = 1,  // nothing asked since the driver started (or since a stop cancelled a request)
    Pending,   // asked; the device has not answered yet
    Armed,     // the device confirmed it, and nothing has stopped the coils since
    Failed,    // refused, unanswered, or interrupted by a stop or a fault: `failure` says which
};

struct ArmProgress {
    ArmState state{ArmState::None};
    Error failure{};  // only when Failed

    static ArmProgress pending() { return {ArmState::Pending, {}}; }
    static ArmProgress armed() { return {ArmState::Armed, {}}; }
    static ArmProgress failed(Error why) { return {ArmState::Failed, std::move(why)}; }
    // For a device that arms at once: its answer as a progress.
    static ArmProgress of(const Result<void>& answer) {
        return answer ? armed() : failed(answer.error());
    }
};

}  // namespace microsteer::coils
