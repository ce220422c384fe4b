#pragma once
// The host driver against the portable amplifier logic over an in-memory link (the tests of
// AmplifierDriver over InMemoryLink share it).

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "microsteer/amplifier/AmplifierCore.h"
#include "microsteer/coils/AmplifierDriver.h"
#include "microsteer/coils/InMemoryTransport.h"

namespace microsteer::test {

using namespace std::chrono_literals;
using namespace microsteer::coils;

// The amplifier logic answering every write, on the steady clock.
struct Peer {
    std::mutex mutex;
    amplifier::AmplifierCore amp;
    std::chrono::steady_clock::time_point start{std::chrono::steady_clock::now()};
    std::atomic<bool> mute{false};  // the board went silent (its replies are dropped)
    explicit Peer(amplifier::AmplifierConfig c) : amp(std::move(c)) {}
    std::chrono::microseconds now() const {
        return std::chrono::duration_cast<std::chrono::microseconds>(
            std::chrono::steady_clock::now() - start);
    }
    void attach(InMemoryLink& link) {
        link.setPeer([this](std::span<const std::uint8_t> bytes, InMemoryLink& l) {
            std::vector<std::uint8_t> out;
            {
                const std::lock_guard lock(mutex);
                amp.receive(bytes, now());
                amp.tick(now());
                out = amp.takeOutput();
            }
            if (!mute.load())
                l.feed(out);
        });
    }
    bool armed() {
        const std::lock_guard lock(mutex);
        amp.tick(now());
        return amp.armed();
    }
};

struct Rig {
    std::shared_ptr<InMemoryLink> link = std::make_shared<InMemoryLink>();
    std::unique_ptr<Peer> peer;
    std::unique_ptr<AmplifierDriver> driver;

    explicit Rig(WireProtocol protocol, AmplifierDriverOptions options = {}) {
        amplifier::AmplifierConfig c;
        c.protocol = protocol == WireProtocol::V1 ? amplifier::AmplifierProtocol::V1
                     : protocol == WireProtocol::SerialTransfer
                         ? amplifier::AmplifierProtocol::SerialTransfer
                         : amplifier::AmplifierProtocol::SerialTransferMain2;
        c.full_scale_A = options.full_scale_A;
        c.noise_sigma_A = 0.0;
        c.slew_A_per_s = 1e6;
        peer = std::make_unique<Peer>(c);
        peer->attach(*link);
        auto l = link;
        driver = std::make_unique<AmplifierDriver>(
            [l]() -> Result<std::unique_ptr<ByteTransport>> {
                return std::unique_ptr<ByteTransport>(std::make_unique<InMemoryTransport>(l));
            },
            protocol,
            protocol == WireProtocol::SerialTransferMain2 ? serialtransfer::Layout::main2()
                                                          : serialtransfer::Layout::standard(),
            options, "in-memory");
    }
};

inline std::vector<v1::Frame> decodeV1(const std::vector<std::uint8_t>& bytes) {
    v1::Decoder d;
    std::vector<v1::Frame> frames;
    d.feed(bytes, frames);
    return frames;
}

template <class Pred>
bool eventually(std::chrono::milliseconds timeout, Pred pred) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (pred())
            return true;
        std::this_thread::sleep_for(2ms);
    }
    return pred();
}

}  // namespace microsteer::test
