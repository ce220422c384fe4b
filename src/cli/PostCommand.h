#pragma once
// One way for the CLI to send a command to either runner: the threaded loop's queue can be
// full (an error to report), the lockstep runner's list cannot.

#include <type_traits>
#include <utility>

#include "microsteer/core/Result.h"
#include "microsteer/pipeline/LoopCommand.h"

namespace microsteer::cli {

template <class Loop>
Result<void> postCommand(Loop& loop, pipeline::LoopCommand command) {
    if constexpr (std::is_void_v<decltype(loop.post(std::move(command)))>) {
        loop.post(std::move(command));
        return {};
    } else {
        return loop.post(std::move(command));
    }
}

}  // namespace microsteer::cli
