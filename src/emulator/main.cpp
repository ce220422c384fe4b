// microsteer-amp-emulator: a six-channel amplifier on a pseudo-terminal. It prints the slave
// path (the "device" to open) as its first stdout line, then one line per state change:
//   [   12.345678] armed
// with seconds since start on the emulator's own steady clock. The amplifier logic is the
// portable AmplifierCore; this file only adds the pty, the clock and the fault injection.

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "microsteer/amplifier/AmplifierCore.h"

namespace {

using namespace microsteer;
using Micros = std::chrono::microseconds;

volatile std::sig_atomic_t g_stop = 0;  // the only thing a signal handler may touch
void onSignal(int) {
    g_stop = 1;
}

struct Options {
    amplifier::AmplifierConfig config;
    std::uint32_t drop_every{0};
    double corrupt_rate{0.0};
    std::optional<double> stall_after_s;
    std::optional<double> overcurrent_at_s;
    std::optional<double> open_coil_at_s;
    std::optional<double> disconnect_after_s;
    // The fault times above count from the emulator's start, or (--fault-clock arm) from the
    // host's first ARM: a test that wants a fault while armed then gets one however long the
    // host took to start on a loaded machine.
    bool faults_from_arm{false};
};

[[noreturn]] void usage(const char* why) {
    std::fprintf(
        stderr,
        "microsteer-amp-emulator: %s\n"
        "usage: microsteer-amp-emulator [--protocol v1|serialtransfer|serialtransfer-main2]\n"
        "  (serialtransfer: the lab's main_new_arduino firmware, 17 floats, duty cycles,\n"
        "  a status every 20 ms; serialtransfer-main2: its older main2, 10 floats, field\n"
        "  slots, never a reply)\n"
        "  [--full-scale-A A]    SerialTransfer: each coil's current at duty 1 (5)\n"
        "  [--log-slots yes]     SerialTransfer: log each command whose slots changed\n"
        "  [--log-coils-ms N]    SerialTransfer: log the six coil outputs every N ms\n"
        "  [--max-current A] [--slew A_PER_S] [--noise A] [--seed N]\n"
        "  [--hello-max-current-mA N] report N mA per coil in HELLO (any int32: a\n"
        "                        faulty firmware; the limit applied stays --max-current)\n"
        "  [--drop-every N]      ignore every N-th valid frame\n"
        "  [--corrupt-rate P]    flip one bit of each byte sent with probability P\n"
        "  [--stall-after S]     stop reading, answering and ticking after S seconds\n"
        "  [--overcurrent-at S]  report an overcurrent on coil 1 at S seconds\n"
        "  [--open-coil-at S]    coil 1 measures 0 A from S seconds on\n"
        "  [--disconnect-after S] close the pseudo-terminal after S seconds and exit\n"
        "  [--fault-clock start|arm] the S above count from the start (default) or\n"
        "                        from the host's first ARM\n"
        "  [--arm-delay S]       v1: act on (and acknowledge) an ARM only S seconds after it\n"
        "                        came; disarmed and answering everything else meanwhile\n"
        "  [--amplifier-version 1.0|1.1] v1: 1.0 is an old amplifier without\n"
        "                        SET_WAVEFORM (NACK unknown type); 1.1 (default) renders it\n"
        "  [--waveform-unknown yes] NACK SET_WAVEFORM as unknown type though HELLO says\n"
        "                        1.1 (a firmware that claims more than it has)\n",
        why);
    std::exit(2);
}

double number(const char* flag, const char* text) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || v < 0) {
        std::fprintf(stderr, "microsteer-amp-emulator: %s needs a non-negative number, not '%s'\n",
                     flag, text);
        std::exit(2);
    }
    return v;
}

// Any int32, negative too: the flag exists to make the emulator report nonsense.
std::int32_t integer32(const char* flag, const char* text) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text, &end, 10);
    if (end == text || *end != '\0' || errno != 0 || v < std::numeric_limits<std::int32_t>::min() ||
        v > std::numeric_limits<std::int32_t>::max()) {
        std::fprintf(stderr, "microsteer-amp-emulator: %s needs a 32-bit integer, not '%s'\n", flag,
                     text);
        std::exit(2);
    }
    return static_cast<std::int32_t>(v);
}

Micros micros(double s) {
    return Micros(static_cast<std::int64_t>(s * 1e6));
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string_view a = argv[i];
        if (a == "--help" || a == "-h")
            usage("a six-channel amplifier on a pseudo-terminal");
        if (i + 1 >= argc)
            usage(("missing value for " + std::string(a)).c_str());
        const char* v = argv[++i];
        if (a == "--protocol") {
            if (std::string_view(v) == "v1") {
                o.config.protocol = amplifier::AmplifierProtocol::V1;
            } else if (std::string_view(v) == "serialtransfer") {
                o.config.protocol = amplifier::AmplifierProtocol::SerialTransfer;
                o.config.firmware_name = "main_new_arduino";
            } else if (std::string_view(v) == "serialtransfer-main2") {
                o.config.protocol = amplifier::AmplifierProtocol::SerialTransferMain2;
                o.config.firmware_name = "main2";
            } else {
                usage("--protocol is v1, serialtransfer or serialtransfer-main2");
            }
        } else if (a == "--full-scale-A") {
            const double fs = number("--full-scale-A", v);
            if (!(fs > 0.0))
                usage("--full-scale-A must be above 0");
            o.config.full_scale_A.fill(fs);
        } else if (a == "--max-current") {
            o.config.max_current_A.fill(number("--max-current", v));
        } else if (a == "--hello-max-current-mA") {
            o.config.hello_max_current_mA = integer32("--hello-max-current-mA", v);
        } else if (a == "--slew") {
            o.config.slew_A_per_s = number("--slew", v);
        } else if (a == "--noise") {
            o.config.noise_sigma_A = number("--noise", v);
        } else if (a == "--seed") {
            o.config.seed = static_cast<std::uint64_t>(number("--seed", v));
        } else if (a == "--drop-every") {
            o.drop_every = static_cast<std::uint32_t>(number("--drop-every", v));
        } else if (a == "--corrupt-rate") {
            o.corrupt_rate = number("--corrupt-rate", v);
            if (o.corrupt_rate > 1.0)
                usage("--corrupt-rate is a probability in [0, 1]");
        } else if (a == "--stall-after") {
            o.stall_after_s = number("--stall-after", v);
        } else if (a == "--overcurrent-at") {
            o.overcurrent_at_s = number("--overcurrent-at", v);
        } else if (a == "--open-coil-at") {
            o.open_coil_at_s = number("--open-coil-at", v);
        } else if (a == "--disconnect-after") {
            o.disconnect_after_s = number("--disconnect-after", v);
        } else if (a == "--amplifier-version") {
            if (std::string_view(v) != "1.0" && std::string_view(v) != "1.1")
                usage("--amplifier-version is 1.0 or 1.1");
            o.config.understands_waveform = std::string_view(v) == "1.1";
            o.config.version_minor = o.config.understands_waveform ? 1 : 0;
        } else if (a == "--waveform-unknown") {
            if (std::string_view(v) != "yes")
                usage("--waveform-unknown takes yes");
            o.config.understands_waveform = false;
        } else if (a == "--log-slots") {
            if (std::string_view(v) != "yes")
                usage("--log-slots takes yes");
            o.config.log_slot_changes = true;
        } else if (a == "--log-coils-ms") {
            const double ms = number("--log-coils-ms", v);
            if (!(ms >= 1.0))
                usage("--log-coils-ms is at least 1");
            o.config.coil_log_period = Micros(static_cast<std::int64_t>(ms * 1000.0));
        } else if (a == "--arm-delay") {
            o.config.arm_reply_delay = micros(number("--arm-delay", v));
        } else if (a == "--fault-clock") {
            if (std::string_view(v) != "start" && std::string_view(v) != "arm")
                usage("--fault-clock is start or arm");
            o.faults_from_arm = std::string_view(v) == "arm";
        } else {
            usage(("unknown flag " + std::string(a)).c_str());
        }
    }
    return o;
}

void logLine(Micros at, const std::string& text) {
    std::printf("[%12.6f] %s\n", static_cast<double>(at.count()) / 1e6, text.c_str());
    std::fflush(stdout);
}

// The pseudo-terminal the host opens as its "device": the master is ours, the slave path is
// what we print.
struct Pty {
    int master{-1};
    int slave{-1};
    std::string slave_path;
};

std::optional<Pty> openRawPty() {
    Pty pty;
    pty.master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (pty.master < 0 || ::grantpt(pty.master) != 0 || ::unlockpt(pty.master) != 0) {
        std::fprintf(stderr, "microsteer-amp-emulator: cannot create a pseudo-terminal: %s\n",
                     std::strerror(errno));
        return std::nullopt;
    }
    std::array<char, 128> name{};
    if (::ptsname_r(pty.master, name.data(), name.size()) != 0) {
        std::fprintf(stderr, "microsteer-amp-emulator: ptsname: %s\n", std::strerror(errno));
        return std::nullopt;
    }
    pty.slave_path = name.data();
    // Holding the slave open keeps the master readable while no host is attached (otherwise
    // reads fail with EIO between hosts), and lets us put the line in raw mode before anyone
    // opens it.
    pty.slave = ::open(name.data(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (pty.slave < 0) {
        std::fprintf(stderr, "microsteer-amp-emulator: cannot open %s: %s\n", name.data(),
                     std::strerror(errno));
        return std::nullopt;
    }
    termios tio{};
    ::tcgetattr(pty.slave, &tio);
    ::cfmakeraw(&tio);
    ::tcsetattr(pty.slave, TCSANOW, &tio);
    return pty;
}

void stopOnSignals() {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
}

std::string describeProtocol(amplifier::AmplifierProtocol protocol) {
    switch (protocol) {
        case amplifier::AmplifierProtocol::V1:
            return "protocol v1, watchdog 200 ms";
        case amplifier::AmplifierProtocol::SerialTransfer:
            return "SerialTransfer, the main_new_arduino firmware (17 floats, duty cycles, "
                   "a status every 20 ms), no watchdog";
        case amplifier::AmplifierProtocol::SerialTransferMain2:
            return "SerialTransfer, the main2 firmware (10 floats, field slots, no replies), "
                   "no watchdog";
    }
    return "?";
}

// The amplifier on the master side of the pty, with the faults the options inject, until a
// signal or an injected disconnect.
class EmulatedAmplifier {
  public:
    EmulatedAmplifier(const Options& options, int master)
        : opt_(options)
        , master_(master)
        , amp_(options.config)
        , rng_(options.config.seed ^ 0x9E3779B97F4A7C15ull) {
        if (opt_.drop_every)
            amp_.setDropEvery(opt_.drop_every);
        if (!opt_.faults_from_arm)
            startFaultClock(Micros{0});
    }

    // Seconds since start on the emulator's own steady clock.
    Micros now() const {
        return std::chrono::duration_cast<Micros>(std::chrono::steady_clock::now() - start_);
    }

    void serve() {
        while (!g_stop) {
            const Micros t = now();
            if (!fault_origin_ && amp_.armed()) {
                startFaultClock(t);
                logLine(t, "fault clock started at the first ARM");
            }
            if (due(opt_.disconnect_after_s, t)) {
                logLine(t, "disconnected: closing the pseudo-terminal (fault injection)");
                return;
            }
            if (!stalled_ && due(opt_.stall_after_s, t)) {
                stalled_ = true;
                logLine(t, "stalled: no more reading, answering or ticking (fault injection)");
            }
            pollfd p{master_, POLLIN, 0};
            const int r = ::poll(&p, 1, 1);
            if (stalled_)
                continue;
            // Bring the coils up to the moment the request is read, so a STATUS measures them
            // after it was asked, as an ADC read on request does; the last tick may be old on
            // a loaded machine (this thread preempted between it and the poll).
            if (r > 0 && (p.revents & POLLIN)) {
                amp_.tick(now());
                receive();
            }
            amp_.tick(now());
            send(amp_.takeOutput());
            for (const auto& e : amp_.takeEvents())
                logLine(e.at, e.text);
        }
    }

  private:
    // Where the fault times count from: the start, or the first ARM once it comes.
    void startFaultClock(Micros origin) {
        fault_origin_ = origin;
        if (opt_.overcurrent_at_s)
            amp_.injectOvercurrentAt(origin + micros(*opt_.overcurrent_at_s), 0);
        if (opt_.open_coil_at_s)
            amp_.injectOpenCoilAt(origin + micros(*opt_.open_coil_at_s), 0);
    }
    bool due(const std::optional<double>& after_s, Micros t) const {
        return fault_origin_ && after_s && t >= *fault_origin_ + micros(*after_s);
    }
    void receive() {
        const ssize_t n = ::read(master_, buf_.data(), buf_.size());
        if (n > 0)
            amp_.receive(std::span(buf_.data(), static_cast<std::size_t>(n)), now());
    }
    void send(std::vector<std::uint8_t> out) {
        if (opt_.corrupt_rate > 0.0) {
            for (auto& b : out) {
                if (uniform_(rng_) < opt_.corrupt_rate)
                    b ^= static_cast<std::uint8_t>(1u << bitpick_(rng_));
            }
        }
        // A host that is not reading loses what does not fit.
        if (!out.empty())
            (void)::write(master_, out.data(), out.size());
    }

    const Options& opt_;
    const int master_;
    amplifier::AmplifierCore amp_;
    std::optional<Micros> fault_origin_;
    bool stalled_{false};
    std::mt19937_64 rng_;
    std::uniform_real_distribution<double> uniform_{0.0, 1.0};
    std::uniform_int_distribution<int> bitpick_{0, 7};
    std::array<std::uint8_t, 4096> buf_{};
    const std::chrono::steady_clock::time_point start_{std::chrono::steady_clock::now()};
};

}  // namespace

int main(int argc, char** argv) {
    const Options opt = parse(argc, argv);
    const std::optional<Pty> pty = openRawPty();
    if (!pty)
        return 1;
    stopOnSignals();
    std::printf("%s\n", pty->slave_path.c_str());
    std::fflush(stdout);

    EmulatedAmplifier amplifier(opt, pty->master);
    logLine(amplifier.now(),
            "ready: " + describeProtocol(opt.config.protocol) + " on " + pty->slave_path);
    amplifier.serve();
    if (g_stop)
        logLine(amplifier.now(), "exiting on signal: every coil zeroed");
    ::close(pty->slave);
    ::close(pty->master);
    return 0;
}
