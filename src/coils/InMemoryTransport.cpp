#include "microsteer/coils/InMemoryTransport.h"

#include <thread>

namespace microsteer::coils {

void InMemoryLink::feed(std::span<const std::uint8_t> bytes) {
    {
        const std::lock_guard lock(mutex_);
        to_read_.insert(to_read_.end(), bytes.begin(), bytes.end());
    }
    readable_.notify_all();
}

std::vector<std::uint8_t> InMemoryLink::written(bool clear) {
    const std::lock_guard lock(mutex_);
    std::vector<std::uint8_t> out = written_;
    if (clear)
        written_.clear();
    return out;
}

void InMemoryLink::setStalled(bool stalled) {
    {
        const std::lock_guard lock(mutex_);
        stalled_ = stalled;
    }
    readable_.notify_all();
}

void InMemoryLink::failNext() {
    const std::lock_guard lock(mutex_);
    fail_next_ = true;
}

void InMemoryLink::unplug() {
    {
        const std::lock_guard lock(mutex_);
        unplugged_ = true;
    }
    readable_.notify_all();
}

void InMemoryLink::setPeer(std::function<void(std::span<const std::uint8_t>, InMemoryLink&)> peer) {
    const std::lock_guard lock(mutex_);
    peer_ = std::move(peer);
}

InMemoryTransport::InMemoryTransport(std::shared_ptr<InMemoryLink> link) : link_(std::move(link)) {}

Result<void> InMemoryTransport::write(std::span<const std::uint8_t> bytes,
                                      std::chrono::milliseconds timeout) {
    std::function<void(std::span<const std::uint8_t>, InMemoryLink&)> peer;
    {
        std::unique_lock lock(link_->mutex_);
        if (link_->unplugged_) {
            return makeError(ErrorCategory::Disconnected, "in-memory link unplugged");
        }
        if (link_->fail_next_) {
            link_->fail_next_ = false;
            return makeError(ErrorCategory::Transient, "in-memory link: injected write failure");
        }
        if (link_->stalled_) {
            link_->readable_.wait_for(lock, timeout);
            return makeError(ErrorCategory::Timeout, "in-memory link stalled: write timed out");
        }
        link_->written_.insert(link_->written_.end(), bytes.begin(), bytes.end());
        peer = link_->peer_;
    }
    if (peer)
        peer(bytes, *link_);
    return {};
}

Result<std::size_t> InMemoryTransport::read(std::span<std::uint8_t> out,
                                            std::chrono::milliseconds timeout) {
    std::unique_lock lock(link_->mutex_);
    link_->readable_.wait_for(lock, timeout, [&] {
        return link_->unplugged_ || link_->fail_next_ ||
               (!link_->stalled_ && !link_->to_read_.empty());
    });
    if (link_->unplugged_)
        return makeError(ErrorCategory::Disconnected, "in-memory link unplugged");
    if (link_->fail_next_) {
        link_->fail_next_ = false;
        return makeError(ErrorCategory::Transient, "in-memory link: injected read failure");
    }
    if (link_->stalled_)
        return std::size_t{0};
    std::size_t n = 0;
    while (n < out.size() && !link_->to_read_.empty()) {
        out[n++] = link_->to_read_.front();
        link_->to_read_.pop_front();
    }
    return n;
}

}  // namespace microsteer::coils
