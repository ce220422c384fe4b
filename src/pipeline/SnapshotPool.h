#pragma once
// Reuses LoopSnapshot objects so that publishing one per frame allocates nothing in steady
// state: a snapshot goes back into use once nobody but the pool holds it (the GUI and the
// recorder drop theirs after painting or writing). Filling a reused snapshot reuses its
// vectors' capacity.

#include <memory>
#include <vector>

#include "microsteer/pipeline/LoopSnapshot.h"

namespace microsteer::pipeline {

class SnapshotPool {
  public:
    explicit SnapshotPool(std::size_t initial = 6) {
        for (std::size_t i = 0; i < initial; ++i)
            pool_.push_back(std::make_shared<LoopSnapshot>());
    }

    // A snapshot that no observer holds; grows the pool when observers hold them all.
    std::shared_ptr<LoopSnapshot> acquire() {
        for (std::shared_ptr<LoopSnapshot>& s : pool_) {
            if (s.use_count() == 1)
                return s;
        }
        pool_.push_back(std::make_shared<LoopSnapshot>());
        return pool_.back();
    }

    std::size_t size() const { return pool_.size(); }

  private:
    std::vector<std::shared_ptr<LoopSnapshot>> pool_;
};

}  // namespace microsteer::pipeline
