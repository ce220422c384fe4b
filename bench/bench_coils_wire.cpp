// Coil link latency over a real pseudo-terminal: the amplifier logic runs on a thread of this
// process behind the pty master, the driver opens the slave exactly as a device.
//  - StatusRoundTrip: queryStatus() -> STATUS_REQUEST on the wire -> STATUS back.
//  - EmergencyStopToZeroOnTheWire: safeStop() call -> the amplifier side decodes SET_CURRENTS
//    with all zeros. Both on one steady clock. Counters: median_us, p99_us.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "microsteer/amplifier/AmplifierCore.h"
#include "microsteer/coils/OpenAmplifier.h"

namespace {

using namespace microsteer;
using Clock = std::chrono::steady_clock;

class PtyAmplifier {
  public:
    PtyAmplifier() {
        master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
        ::grantpt(master_);
        ::unlockpt(master_);
        std::array<char, 128> name{};
        ::ptsname_r(master_, name.data(), name.size());
        path_ = name.data();
        slave_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY);
        termios tio{};
        ::tcgetattr(slave_, &tio);
        ::cfmakeraw(&tio);
        ::tcsetattr(slave_, TCSANOW, &tio);
        thread_ = std::thread([this] { run(); });
    }
    ~PtyAmplifier() {
        stop_ = true;
        thread_.join();
        ::close(slave_);
        ::close(master_);
    }
    const std::string& path() const { return path_; }
    // Time the amplifier side last decoded an all-zero SET_CURRENTS, and the count so far.
    std::uint64_t zeroCount() const { return zero_count_.load(); }
    Clock::time_point lastZero() const {
        const std::lock_guard lock(mutex_);
        return last_zero_;
    }
    std::uint64_t nonZeroCount() const { return non_zero_count_.load(); }

  private:
    void run() {
        amplifier::AmplifierConfig c;
        amplifier::AmplifierCore amp(c);
        coils::v1::Decoder watch;
        std::vector<coils::v1::Frame> frames;
        const auto start = Clock::now();
        std::array<std::uint8_t, 4096> buf{};
        while (!stop_) {
            pollfd p{master_, POLLIN, 0};
            ::poll(&p, 1, 1);
            const auto now =
                std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start);
            if (p.revents & POLLIN) {
                const ssize_t n = ::read(master_, buf.data(), buf.size());
                if (n > 0) {
                    const auto bytes = std::span(buf.data(), static_cast<std::size_t>(n));
                    frames.clear();
                    watch.feed(bytes, frames);
                    for (const auto& f : frames) {
                        if (f.type != coils::v1::MessageType::SetCurrents)
                            continue;
                        if (*coils::v1::decodeCurrents(f.payload) == coils::v1::Milliamps6{}) {
                            {
                                const std::lock_guard lock(mutex_);
                                last_zero_ = Clock::now();
                            }
                            zero_count_.fetch_add(1);
                        } else {
                            non_zero_count_.fetch_add(1);
                        }
                    }
                    amp.receive(bytes, now);
                }
            }
            amp.tick(now);
            const auto out = amp.takeOutput();
            if (!out.empty())
                (void)!::write(master_, out.data(), out.size());
            amp.takeEvents();
        }
    }

    int master_{-1};
    int slave_{-1};
    std::string path_;
    std::atomic<bool> stop_{false};
    mutable std::mutex mutex_;
    Clock::time_point last_zero_{};
    std::atomic<std::uint64_t> zero_count_{0};
    std::atomic<std::uint64_t> non_zero_count_{0};
    std::thread thread_;
};

void report(benchmark::State& state, std::vector<double> us) {
    if (us.empty())
        return;
    std::sort(us.begin(), us.end());
    state.counters["median_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
    state.counters["samples"] = static_cast<double>(us.size());
}

// io_priority: the driver's I/O thread SCHED_FIFO priority, 0 = normal scheduling.
std::unique_ptr<coils::AmplifierDriver> openDriver(const PtyAmplifier& amp, int io_priority = 0) {
    coils::AmplifierSpec spec;
    spec.device = "tty:" + amp.path();
    spec.options.io_thread_priority = io_priority;
    auto d = coils::openAmplifierDriver(spec);
    return d.ok() ? std::move(d.value()) : nullptr;
}

// Arg: the I/O thread's real-time priority (0 = normal, the baseline; 21 = the default).
void BM_StatusRoundTrip(benchmark::State& state) {
    PtyAmplifier amp;
    auto d = openDriver(amp, static_cast<int>(state.range(0)));
    if (!d) {
        state.SkipWithError("cannot open the pty amplifier");
        return;
    }
    std::vector<double> us;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        const auto s = d->queryStatus(std::chrono::milliseconds(1000));
        const auto t1 = Clock::now();
        if (s.ok())
            us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    report(state, std::move(us));
}
BENCHMARK(BM_StatusRoundTrip)
    ->Arg(0)
    ->Arg(21)
    ->Iterations(500)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// Arg: the I/O thread's real-time priority (0 = normal, the baseline; 21 = the default).
void BM_EmergencyStopToZeroOnTheWire(benchmark::State& state) {
    PtyAmplifier amp;
    auto d = openDriver(amp, static_cast<int>(state.range(0)));
    if (!d) {
        state.SkipWithError("cannot open the pty amplifier");
        return;
    }
    std::vector<double> us;
    for (auto _ : state) {
        state.PauseTiming();
        bool ready = d->arm().ok() && d->apply({1, 0, 0, 0, 0, 0}).ok();
        const auto before = amp.nonZeroCount();
        const auto wait_until = Clock::now() + std::chrono::seconds(2);
        while (ready && amp.nonZeroCount() == before && Clock::now() < wait_until) {
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        const auto zeros = amp.zeroCount();
        state.ResumeTiming();
        const auto t0 = Clock::now();
        d->safeStop();
        while (amp.zeroCount() == zeros && Clock::now() - t0 < std::chrono::seconds(2)) {
            std::this_thread::yield();  // 2 shared cores: do not starve the two link threads
        }
        if (ready && amp.zeroCount() != zeros) {
            us.push_back(std::chrono::duration<double, std::micro>(amp.lastZero() - t0).count());
        }
    }
    report(state, std::move(us));
}
BENCHMARK(BM_EmergencyStopToZeroOnTheWire)
    ->Arg(0)
    ->Arg(21)
    ->Iterations(200)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
