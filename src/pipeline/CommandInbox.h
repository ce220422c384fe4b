#pragma once
// The loop thread's commands (LoopCommand) from the threads that send them: the GUI thread,
// the GUI's device worker (a new loop's field mode), the CLI's main thread, tests. The loop
// side is an SPSC ring: draining takes no lock and allocates nothing. There can be more than
// one producer thread, so producers take `producers_` for the length of one push: a mutex that
// only producers share and the loop thread never takes. A producer may wait for another
// producer's push (a slot's move), never for the loop; the loop never waits for anyone.
// A full ring refuses the command with an error for the caller: it never blocks.

#include <cstddef>
#include <mutex>
#include <string>

#include "SpscRing.h"
#include "microsteer/core/Result.h"
#include "microsteer/pipeline/LoopCommand.h"

namespace microsteer::pipeline {

class CommandInbox {
  public:
    // The loop takes every command once a frame; 64 is two seconds of a user turning a dial
    // at 30 fps with no frame coming, far more than a frame ever holds.
    static constexpr std::size_t kCapacity = 64;

    // Any thread.
    Result<void> post(LoopCommand command) {
        {
            const std::lock_guard lock(producers_);
            if (ring_.tryPush(std::move(command)))
                return {};
        }
        return makeError(ErrorCategory::Transient,
                         "the loop's command queue is full (" + std::to_string(kCapacity) +
                             " commands not yet taken; the loop takes them once a frame, so no "
                             "frame has reached it for a while): command not sent");
    }

    // The loop thread only: hands each command to `handle(const LoopCommand&)`, oldest first.
    template <class Handle>
    std::size_t drain(Handle&& handle) {
        return ring_.drain(handle);
    }

  private:
    std::mutex producers_;
    SpscRing<LoopCommand, kCapacity> ring_;
};

}  // namespace microsteer::pipeline
