#include "microsteer/coils/AmplifierDriver.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "AmplifierHello.h"
#include "IoWakeup.h"
#include "LinkProtocol.h"
#include "RenderedWaveform.h"
#include "SerialTransferLink.h"
#include "V1Link.h"
#include "microsteer/coils/CoilFaultText.h"
#include "microsteer/core/Clock.h"
#include "microsteer/core/ThreadPriority.h"

namespace microsteer::coils {

namespace {

using std::chrono::milliseconds;
constexpr milliseconds kReadSlice{1};      // the I/O loop's period when nothing arrives
constexpr milliseconds kRetryPeriod{150};  // HELLO / ARM resend while unanswered

std::string formatAmps(double a) {
    std::array<char, 32> buf{};
    std::snprintf(buf.data(), buf.size(), "%.3f A", a);
    return buf.data();
}

Error notArmed() {
    return makeError(ErrorCategory::InvalidArgument,
                     "coils are not armed: arm them first (after a fault or an emergency "
                     "stop, arming is the explicit way back)");
}

// Whether a new waveform differs enough from the one playing that the coils need time to
// follow it before their measurements are judged (the open/shorted-coil check).
bool movesTheCoils(const std::optional<CoilWaveform_A>& before, const CoilWaveform_A& after,
                   double threshold_A) {
    if (!before)
        return true;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        if (std::abs(after.bias_A[k] - before->bias_A[k]) +
                std::hypot(after.cos_A[k] - before->cos_A[k], after.sin_A[k] - before->sin_A[k]) >
            threshold_A)
            return true;
    }
    return false;
}

std::uint32_t bit(CoilFault f) {
    return static_cast<std::uint32_t>(f);
}

CurrentEncoding encodingOf(WireProtocol protocol) {
    return protocol == WireProtocol::V1 ? CurrentEncoding::Milliamps : CurrentEncoding::Float32;
}

// The host's limits in the wire's own units, toward zero, so that "within the limit" means the
// same before and after encoding. A SerialTransfer firmware clips a duty above 1 coil by coil
// (main_new_arduino.ino line 339), which would turn the field: its limit is the full scale.
CoilCurrents_A onTheWiresGrid(const AmplifierDriverOptions& options, WireProtocol protocol) {
    CoilCurrents_A grid{};
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        double limit = options.max_current_A[i];
        if (isSerialTransfer(protocol) && options.full_scale_A[i] < limit)
            limit = options.full_scale_A[i];
        grid[i] = quantiseTowardZero_A(encodingOf(protocol), limit);
    }
    return grid;
}

std::unique_ptr<LinkProtocol> makeLink(WireProtocol protocol, const serialtransfer::Layout& layout,
                                       const CoilCurrents_A& full_scale_A) {
    switch (protocol) {
        case WireProtocol::V1:
            break;
        case WireProtocol::SerialTransfer:
            return std::make_unique<SerialTransferLink>(SerialTransferFirmware::MainNewArduino,
                                                        layout, full_scale_A);
        case WireProtocol::SerialTransferMain2:
            return std::make_unique<SerialTransferLink>(SerialTransferFirmware::Main2, layout,
                                                        full_scale_A);
    }
    return std::make_unique<V1Link>();
}

}  // namespace

const char* toString(WireProtocol protocol) {
    switch (protocol) {
        case WireProtocol::V1:
            return "v1";
        case WireProtocol::SerialTransfer:
            return "serialtransfer";
        case WireProtocol::SerialTransferMain2:
            return "serialtransfer-main2";
    }
    return "?";
}

bool isSerialTransfer(WireProtocol protocol) {
    return protocol != WireProtocol::V1;
}

Result<WireProtocol> parseWireProtocol(std::string_view text) {
    if (text == "v1" || text.empty())
        return WireProtocol::V1;
    if (text == "serialtransfer")
        return WireProtocol::SerialTransfer;
    if (text == "serialtransfer-main2")
        return WireProtocol::SerialTransferMain2;
    return makeError(ErrorCategory::InvalidArgument,
                     "unknown coil protocol '" + std::string(text) +
                         "': use v1 (microsteer amplifiers), serialtransfer (the lab's "
                         "main_new_arduino firmware) or serialtransfer-main2 (its older main2)");
}

// Everything only the I/O thread touches.
struct AmplifierDriver::IoState {
    std::unique_ptr<ByteTransport> transport;
    std::unique_ptr<LinkProtocol> link;
    std::vector<std::uint8_t> out;
    std::vector<LinkEvent> events;
    bool armed{false};
    CoilCurrents_A commanded{};
    SteadyTime last_command{};
    SteadyTime last_fresh_command{};  // the newest apply() (or the arm request)
    SteadyTime last_status_request{};
    SteadyTime last_status{};  // the newest STATUS (ReplyModel::StatusStream's silence)
    std::optional<SteadyTime> first_unanswered;  // oldest request sent since the last reply
    std::uint64_t seen_stop{0};
    std::uint64_t handled_arm{0};
    std::optional<std::uint16_t> arm_sequence;
    std::uint16_t armed_at_sequence{0};
    SteadyTime arm_deadline{};
    SteadyTime arm_last_sent{};
    std::uint64_t handled_query{0};
    std::optional<std::uint16_t> query_sequence;
    bool query_any_status{false};  // SerialTransfer: the next measured reply answers it
    RenderedWaveform rendered;     // what the amplifier plays (SET_WAVEFORM), as far as we know
    std::optional<std::uint16_t> waveform_sequence;  // the newest SET_WAVEFORM sent
    std::uint16_t status_sequence{0};                // the newest STATUS_REQUEST sent
    CoilCurrents_A settle_reference{};
    SteadyTime settle_since{};
    int mismatches{0};
    std::uint64_t transport_errors{0};
    bool disconnected{false};
};

AmplifierDriver::AmplifierDriver(TransportFactory factory, WireProtocol protocol,
                                 serialtransfer::Layout layout, AmplifierDriverOptions options,
                                 std::string description)
    : options_(options)
    , description_(std::move(description))
    , protocol_(protocol)
    , layout_(std::move(layout))
    , layout_has_rolling_slots_(
          protocol == WireProtocol::SerialTransfer
              ? layoutHasRollingSlots(layout_, SerialTransferFirmware::MainNewArduino)
              : layoutHasRollingSlots(layout_, SerialTransferFirmware::Main2))
    , factory_(std::move(factory))
    , limits_A_(onTheWiresGrid(options, protocol))
    , wakeup_(std::make_unique<IoWakeup>()) {
    status_.message = "connecting to " + description_;
    thread_ = std::thread([this] { run(); });
}

AmplifierDriver::~AmplifierDriver() {
    safeStop();
    exit_.store(true);
    if (thread_.joinable())
        thread_.join();
}

void AmplifierDriver::safeStop() noexcept {
    // Atomics only: no lock, no allocation, nothing that can throw or wait. The I/O thread
    // puts zeros and DISARM on the wire at once (woken by the eventfd; else within a read slice).
    armed_.store(false);
    stop_generation_.fetch_add(1);
    wakeup_->notify();  // out of its poll now, not after the read slice
}

std::string AmplifierDriver::describe() const {
    std::string d = "amplifier (" + std::string(toString(protocol_)) + ") on " + description_;
    if (protocol_ == WireProtocol::SerialTransferMain2)
        d += " (unconfirmed: the main2 firmware never replies, nothing the coils do is confirmed)";
    return d;
}

CoilStatus AmplifierDriver::status() const {
    CoilStatus s;
    statusInto(s);
    return s;
}

void AmplifierDriver::statusInto(CoilStatus& out) const {
    const std::lock_guard lock(mutex_);
    out = status_;                           // copy-assignment: the message reuses out's capacity
    out.armed = out.armed && armed_.load();  // a safeStop() shows at once, before the I/O thread
}

CoilCurrents_A AmplifierDriver::limits_A() const {
    const std::lock_guard lock(mutex_);
    return limits_A_;
}

AcceptedCurrents AmplifierDriver::acceptedCurrents() const {
    const std::lock_guard lock(mutex_);
    return AcceptedCurrents{limits_A_, encodingOf(protocol_)};
}

Result<void> AmplifierDriver::acceptHello(const v1::HelloInfo& hello, const std::string& device) {
    Result<CoilCurrents_A> amplifier_max_A = acceptedHelloLimits_A(hello, device);
    if (!amplifier_max_A)
        return amplifier_max_A.error();
    const std::lock_guard lock(mutex_);
    hello_ = hello;
    std::string narrowed;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        // Whole milliamperes already: the minimum stays on the wire's grid.
        if (amplifier_max_A.value()[i] < limits_A_[i]) {
            limits_A_[i] = amplifier_max_A.value()[i];
            narrowed += (narrowed.empty() ? "" : ", ") + std::string("coil ") +
                        std::to_string(i + 1) + " " + formatAmps(limits_A_[i]);
        }
    }
    const bool renders =
        protocol_ == WireProtocol::V1 &&
        (hello.version_major > 1 || (hello.version_major == 1 && hello.version_minor >= 1));
    waveform_support_ = renders ? WaveformSupport::Yes : WaveformSupport::No;
    if (!renders) {
        waveform_refusal_ = "the amplifier " + describeFirmware(hello) +
                            " predates protocol 1.1 and renders no waveform (SET_WAVEFORM): "
                            "the rotating field is sampled on the host, one SET_CURRENTS a frame";
    }
    status_.message = "connected to " + describeFirmware(hello) + " on " + device;
    if (!narrowed.empty())
        status_.message += "; the amplifier's own limit (HELLO) applies: " + narrowed;
    return {};
}

std::string AmplifierDriver::ioThreadScheduling() const {
    const std::lock_guard lock(mutex_);
    return io_thread_scheduling_;
}

std::optional<v1::HelloInfo> AmplifierDriver::firmware() const {
    const std::lock_guard lock(mutex_);
    return hello_;
}

Result<void> AmplifierDriver::waitConnected(milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!result_cv_.wait_for(lock, timeout,
                             [&] { return connection_ != Connection::Connecting; })) {
        return makeError(ErrorCategory::Timeout,
                         "no answer from the amplifier on " + description_ + " within " +
                             std::to_string(timeout.count()) +
                             " ms (powered? right port, protocol and baud?)");
    }
    if (connection_ == Connection::Failed)
        return connection_error_;
    return {};
}

void AmplifierDriver::requestArm() {
    const std::lock_guard lock(mutex_);
    if (connection_ != Connection::Connected || !status_.connected) {
        arm_refused_ = makeError(ErrorCategory::Disconnected,
                                 "cannot arm: the amplifier on " + description_ +
                                     " is not connected (" + status_.message + ")");
        return;
    }
    arm_refused_.reset();
    arm_stop_generation_ = stop_generation_.load();
    ++arm_requested_;
    wakeup_->notify();
}

ArmProgress AmplifierDriver::armProgress() const {
    const std::lock_guard lock(mutex_);
    if (arm_refused_)
        return ArmProgress::failed(*arm_refused_);
    // A stop since the request cancelled it, whatever the I/O thread has done with it yet.
    if (arm_requested_ == 0 || stop_generation_.load() != arm_stop_generation_)
        return {};
    if (arm_done_ < arm_requested_)
        return ArmProgress::pending();
    if (!arm_result_)
        return ArmProgress::failed(arm_result_.error());
    return armed_.load() ? ArmProgress::armed() : ArmProgress{};
}

Result<void> AmplifierDriver::apply(const CoilCurrents_A& currents_A) {
    if (!armed_.load())
        return notArmed();
    std::unique_lock lock(mutex_);
    if (!status_.connected) {
        return makeError(ErrorCategory::Disconnected, "amplifier disconnected: " + status_.message);
    }
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        // No tolerance: the limiter's output is on the wire's grid and within these limits.
        if (!std::isfinite(currents_A[i]) || std::abs(currents_A[i]) > limits_A_[i]) {
            return makeError(ErrorCategory::InvalidArgument,
                             "coil " + std::to_string(i + 1) + ": " + formatAmps(currents_A[i]) +
                                 " is beyond its limit of " + formatAmps(limits_A_[i]) +
                                 " (the current limiter must run before the driver)");
        }
    }
    pending_currents_ = currents_A;
    currents_pending_ = true;
    waveform_pending_ = false;
    wakeup_->notify();
    return {};
}

std::optional<Error> AmplifierDriver::waveformRefusal() const {
    if (isSerialTransfer(protocol_)) {
        if (layout_has_rolling_slots_)
            return std::nullopt;
        return makeError(ErrorCategory::InvalidArgument,
                         "the SerialTransfer layout (" + layout_.describe() +
                             ") lacks the firmware's rolling-field slots: the rotating field is "
                             "sampled on the host, one command a frame");
    }
    if (waveform_support_ == WaveformSupport::Yes)
        return std::nullopt;
    return makeError(ErrorCategory::InvalidArgument, waveform_refusal_.empty()
                                                         ? "the amplifier has not said (HELLO) "
                                                           "whether it renders waveforms"
                                                         : waveform_refusal_);
}

serialtransfer::RollingFieldFit AmplifierDriver::rollingFit(const CoilWaveform_A& waveform) const {
    return serialtransfer::fitRollingField(
        waveform, options_.full_scale_A, limits_A_,
        rollingFirmwareOf(protocol_ == WireProtocol::SerialTransfer
                              ? SerialTransferFirmware::MainNewArduino
                              : SerialTransferFirmware::Main2));
}

bool AmplifierDriver::canRender(const CoilWaveform_A& waveform) const {
    const std::lock_guard lock(mutex_);  // no Error built here: the loop asks every frame
    if (!isSerialTransfer(protocol_))
        return waveform_support_ == WaveformSupport::Yes;
    return layout_has_rolling_slots_ &&
           rollingFit(waveform).refusal == serialtransfer::RollingFieldRefusal::None;
}

bool AmplifierDriver::rendersWaveforms() const {
    const std::lock_guard lock(mutex_);
    return !waveformRefusal();
}

void AmplifierDriver::waveformUnknownToTheAmplifier() {
    const std::lock_guard lock(mutex_);
    waveform_support_ = WaveformSupport::No;
    waveform_pending_ = false;
    waveform_refusal_ =
        "the amplifier answered SET_WAVEFORM with NACK unknown type (a protocol "
        "1.0 amplifier?): the rotating field is sampled on the host, one "
        "SET_CURRENTS a frame, for this session";
}

Result<void> AmplifierDriver::applyWaveform(const CoilWaveform_A& waveform) {
    if (!armed_.load())
        return notArmed();
    std::unique_lock lock(mutex_);
    if (std::optional<Error> refusal = waveformRefusal())
        return *refusal;
    if (!status_.connected)
        return makeError(ErrorCategory::Disconnected, "amplifier disconnected: " + status_.message);
    if (!std::isfinite(waveform.frequency_Hz)) {
        return makeError(ErrorCategory::InvalidArgument,
                         "waveform frequency is not a number: refused");
    }
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        // The exact peak over a turn, as the amplifier checks it (NACK over limit otherwise).
        const double peak_A = waveform.peak_A(i);
        if (!std::isfinite(peak_A) || peak_A > limits_A_[i]) {
            return makeError(ErrorCategory::InvalidArgument,
                             "coil " + std::to_string(i + 1) + ": a waveform peaking at " +
                                 formatAmps(peak_A) + " is beyond its limit of " +
                                 formatAmps(limits_A_[i]) +
                                 " (the waveform must be limited before the driver)");
        }
    }
    if (isSerialTransfer(protocol_)) {
        const serialtransfer::RollingFieldFit fit = rollingFit(waveform);
        if (fit.refusal != serialtransfer::RollingFieldRefusal::None) {
            return makeError(ErrorCategory::InvalidArgument,
                             serialtransfer::describeRefusal(
                                 fit, protocol_ == WireProtocol::SerialTransfer
                                          ? serialtransfer::RollingFirmware::MainNewArduino
                                          : serialtransfer::RollingFirmware::Main2));
        }
    }
    pending_waveform_ = waveform;
    waveform_pending_ = true;
    currents_pending_ = false;
    wakeup_->notify();
    return {};
}

Result<CoilStatus> AmplifierDriver::queryStatus(milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!status_.connected) {
        return makeError(ErrorCategory::Disconnected, "amplifier disconnected: " + status_.message);
    }
    const std::uint64_t ticket = ++query_requested_;
    wakeup_->notify();
    if (!result_cv_.wait_for(lock, timeout, [&] { return query_done_ >= ticket; })) {
        return makeError(ErrorCategory::Timeout,
                         "no STATUS reply within " + std::to_string(timeout.count()) + " ms");
    }
    if (!query_result_.ok())
        return query_result_.error();
    return status_;
}

void AmplifierDriver::run() {
    if (options_.io_thread_priority > 0) {
        const ThreadPriorityReport r = requestRealtimePriorityForThisThread(
            options_.io_thread_priority, "amplifier I/O thread");
        const std::lock_guard lock(mutex_);
        io_thread_scheduling_ = r.text;
    }
    IoState io;
    io.link = makeLink(protocol_, layout_, options_.full_scale_A);
    const ReplyModel replies = io.link->replyModel();

    auto finishConnection = [&](std::optional<Error> error) {
        {
            const std::lock_guard lock(mutex_);
            if (connection_ != Connection::Connecting)
                return;
            if (error) {
                connection_ = Connection::Failed;
                connection_error_ = *error;
                status_.connected = false;
                status_.fault_flags |= bit(CoilFault::LinkLost);
                status_.message = error->message;
            } else {
                connection_ = Connection::Connected;
                status_.connected = true;
            }
        }
        result_cv_.notify_all();
    };
    auto finishArm = [&](Result<void> result) {
        io.arm_sequence.reset();
        {
            const std::lock_guard lock(mutex_);
            arm_done_ = io.handled_arm;
            arm_result_ = std::move(result);
        }
        result_cv_.notify_all();
    };
    auto finishQuery = [&](Result<void> result) {
        io.query_sequence.reset();
        io.query_any_status = false;
        {
            const std::lock_guard lock(mutex_);
            query_done_ = io.handled_query;
            query_result_ = std::move(result);
        }
        result_cv_.notify_all();
    };
    auto onDisconnected = [&](const Error& e) {
        io.disconnected = true;
        io.armed = false;
        armed_.store(false);
        {
            const std::lock_guard lock(mutex_);
            status_.connected = false;
            status_.armed = false;
            status_.commanded_A = {};
            status_.fault_flags |= bit(CoilFault::LinkLost);
            status_.message = "amplifier disconnected: " + e.message;
        }
        finishConnection(e);
        {
            // Anyone waiting in arm() or queryStatus() gets the reason at once.
            const std::lock_guard lock(mutex_);
            io.handled_arm = arm_requested_;
            io.handled_query = query_requested_;
        }
        finishArm(e);
        finishQuery(e);
    };
    // Sends one request; false once the transport is gone.
    auto send = [&](LinkRequest request, const CoilCurrents_A& currents) -> std::uint16_t {
        if (io.disconnected)
            return 0;
        io.out.clear();
        const std::uint16_t seq = io.link->encode(request, currents, io.out);
        if (io.out.empty())
            return seq;
        const auto w = io.transport->write(io.out, options_.write_timeout);
        const SteadyTime now = SteadyClock::now();
        if (!w.ok()) {
            if (w.error().category == ErrorCategory::Disconnected) {
                onDisconnected(w.error());
                return seq;
            }
            ++io.transport_errors;
            // A device that does not take bytes is as silent as one that does not answer.
            if (!io.first_unanswered)
                io.first_unanswered = now;
            return seq;
        }
        if (io.link->expectsReply(request) && !io.first_unanswered)
            io.first_unanswered = now;
        if (request == LinkRequest::SetCurrents || request == LinkRequest::Heartbeat ||
            request == LinkRequest::SetWaveform) {
            io.last_command = now;
        }
        // Either replaces a playing waveform on the amplifier (and so does its refusal of
        // SET_CURRENTS, which latches a fault here).
        if (request == LinkRequest::SetCurrents || request == LinkRequest::Disarm)
            io.rendered.stop();
        return seq;
    };
    // Zeros and DISARM on the wire, state to disarmed; `fault` bits latch until arm().
    auto wireSafeStop = [&](std::uint32_t fault, const std::string& why) {
        const bool was_armed = io.armed;
        io.armed = false;
        armed_.store(false);
        io.commanded = {};
        // The state first: a stalled port can hold each write for write_timeout, and nobody
        // may read "armed" meanwhile. Then zeros and DISARM.
        {
            const std::lock_guard lock(mutex_);
            currents_pending_ = false;
            status_.armed = false;
            status_.commanded_A = {};
            status_.fault_flags |= fault;
            if (!why.empty())
                status_.message = why;
        }
        // Without ARM on the wire, DISARM is itself a command of zeros.
        if (was_armed && io.link->hasArm())
            send(LinkRequest::SetCurrents, CoilCurrents_A{});
        send(LinkRequest::Disarm, CoilCurrents_A{});
        if (io.arm_sequence) {
            finishArm(makeError(ErrorCategory::Transient, "arming interrupted: " + why));
        }
    };
    // A waveform goes on the wire only when it differs from the one playing: the same one
    // again is a refresh (last_fresh_command), and HEARTBEAT keeps the amplifier fed.
    auto sendWaveform = [&](const CoilWaveform_A& waveform, SteadyTime now) {
        if (io.rendered.playing() && *io.rendered.waveform() == waveform)
            return;
        if (movesTheCoils(io.rendered.waveform(), waveform, options_.mismatch_abs_A / 2)) {
            io.settle_since = now;
            io.mismatches = 0;
        }
        io.link->stageWaveform(waveform);
        io.waveform_sequence = send(LinkRequest::SetWaveform, CoilCurrents_A{});
        // io.commanded stays the last SET_CURRENTS: what an amplifier that refuses this
        // waveform keeps doing.
        io.rendered.sent(waveform, SteadyClock::now());
    };
    // What a STATUS should measure: the static command, or what the amplifier renders of its
    // waveform between that STATUS's request and its reply (with the phase it cannot know).
    using Expectation = RenderedWaveform::Expectation;
    auto expectation = [&](std::uint16_t status_sequence, const CoilCurrents_A& measured_A,
                           SteadyTime now) {
        Expectation x{io.commanded, {}};
        if (!io.rendered.playing())
            return x;
        if (isSerialTransfer(protocol_)) {
            // The board's phase is its own micros(): take the one this status shows.
            x = RenderedWaveform::atMeasuredPhase(*io.rendered.waveform(), measured_A);
            const std::lock_guard lock(mutex_);
            status_.commanded_A = x.current_A;
            return x;
        }
        const std::optional<Expectation> r = status_sequence == io.status_sequence
                                                 ? io.rendered.expected(io.last_status_request, now)
                                                 : std::nullopt;
        if (!r) {
            // Not yet acknowledged: nothing is known of its phase, so only its envelope.
            for (std::size_t i = 0; i < kCoilCount; ++i) {
                x.current_A[i] = io.rendered.waveform()->bias_A[i];
                x.spread_A[i] = io.rendered.waveform()->peak_A(i);
            }
            return x;
        }
        const std::lock_guard lock(mutex_);
        status_.commanded_A = r->current_A;
        return *r;
    };
    auto publishErrors = [&] {
        const std::lock_guard lock(mutex_);
        status_.errors_counted = io.link->errors() + io.transport_errors;
    };

    if (isSerialTransfer(protocol_)) {
        if (Result<void> fs = serialtransfer::validateFullScale(options_.full_scale_A,
                                                                "the amplifier on " + description_);
            !fs) {
            finishConnection(fs.error());
            return;
        }
    }
    auto transport = factory_();
    if (!transport.ok()) {
        onDisconnected(transport.error());
        return;
    }
    io.transport = std::move(transport.value());

    std::array<std::uint8_t, 512> buffer{};
    auto pump = [&](milliseconds slice) {
        const auto r = io.transport->readOrWake(buffer, slice, wakeup_->fd());
        wakeup_->drain();  // whatever woke it is looked at on this pass of the loop
        if (!r.ok()) {
            if (r.error().category == ErrorCategory::Disconnected) {
                onDisconnected(r.error());
            } else {
                ++io.transport_errors;
            }
            return;
        }
        io.events.clear();
        if (*r > 0)
            io.link->decode(std::span(buffer.data(), *r), io.events);
    };

    // Handshake: HELLO for v1; main_new_arduino's status stream must have begun; main2 never
    // answers, so a command of zeros on an open port is all there is.
    if (replies == ReplyModel::None) {
        send(LinkRequest::Disarm, CoilCurrents_A{});
        {
            const std::lock_guard lock(mutex_);
            status_.message = "connected to the main2 firmware on " + io.transport->describe() +
                              ": it never replies, so nothing the coils do is confirmed (no "
                              "measured currents, no fault detection, no watchdog)";
        }
        finishConnection(io.disconnected ? std::optional<Error>(makeError(
                                               ErrorCategory::Disconnected,
                                               "the port closed during the first command"))
                                         : std::nullopt);
        if (io.disconnected)
            return;
    } else {
        const LinkRequest hello =
            io.link->hasHandshake() ? LinkRequest::Hello : LinkRequest::Disarm;
        const SteadyTime deadline = SteadyClock::now() + options_.handshake_timeout;
        SteadyTime last_sent{};
        bool done = false;
        while (!done && !io.disconnected && !exit_.load()) {
            const SteadyTime now = SteadyClock::now();
            if (now >= deadline) {
                finishConnection(makeError(
                    ErrorCategory::Timeout,
                    "no " + std::string(io.link->hasHandshake() ? "HELLO reply" : "reply") +
                        " from the amplifier on " + io.transport->describe() + " (" +
                        io.link->name() + ") within " +
                        std::to_string(options_.handshake_timeout.count()) +
                        " ms: is it powered, is it the right port, protocol and baud?"));
                return;
            }
            if (now - last_sent >= kRetryPeriod) {
                send(hello, CoilCurrents_A{});
                last_sent = now;
            }
            pump(kReadSlice);
            for (const LinkEvent& e : io.events) {
                if (io.link->hasHandshake() && e.kind == LinkEvent::Kind::HelloReply) {
                    if (Result<void> ok = acceptHello(*e.hello, io.transport->describe()); !ok) {
                        finishConnection(ok.error());  // nothing armed, nothing sent but HELLO
                        return;
                    }
                    done = true;
                } else if (!io.link->hasHandshake() && e.kind == LinkEvent::Kind::Status) {
                    const std::lock_guard lock(mutex_);
                    status_.measured_A = e.measured_A;
                    status_.message = "connected to the main_new_arduino firmware on " +
                                      io.transport->describe() +
                                      " (its status stream runs; it has no watchdog: zeros are "
                                      "sent on every stop)";
                    done = true;
                }
            }
        }
        if (!done)
            return;
        io.first_unanswered.reset();
        finishConnection(std::nullopt);
    }
    io.last_status = SteadyClock::now();
    io.seen_stop = stop_generation_.load();

    while (!io.disconnected) {
        SteadyTime now = SteadyClock::now();

        // 1. Stops first, so nothing queued before a stop can follow it onto the wire.
        if (const std::uint64_t g = stop_generation_.load(); g != io.seen_stop) {
            io.seen_stop = g;
            wireSafeStop(0, io.armed || io.arm_sequence ? "stopped: coils commanded to zero"
                                                        : std::string{});
        }
        if (exit_.load())
            break;

        // 2. Arm requests.
        std::uint64_t arm_ticket = 0;
        bool arm_cancelled = false;  // a stop came after the request: it never goes out
        std::uint64_t query_ticket = 0;
        CoilCurrents_A new_currents{};
        bool have_currents = false;
        CoilWaveform_A new_waveform{};
        bool have_waveform = false;
        {
            const std::lock_guard lock(mutex_);
            if (arm_requested_ > io.handled_arm) {
                arm_ticket = arm_requested_;
                arm_cancelled = arm_stop_generation_ != stop_generation_.load();
            }
            if (query_requested_ > io.handled_query)
                query_ticket = query_requested_;
            if (currents_pending_) {
                new_currents = pending_currents_;
                currents_pending_ = false;
                have_currents = true;
            }
            if (waveform_pending_) {
                new_waveform = pending_waveform_;
                waveform_pending_ = false;
                have_waveform = true;
            }
        }
        if (arm_ticket != 0 && arm_cancelled) {
            io.handled_arm = arm_ticket;
            finishArm(makeError(ErrorCategory::Transient,
                                "arming cancelled: the coils were stopped before ARM went out"));
        } else if (arm_ticket != 0) {
            io.handled_arm = arm_ticket;
            {
                const std::lock_guard lock(mutex_);
                status_.fault_flags = 0;  // arming is the explicit acknowledgement of faults
                status_.message = "arming";
            }
            io.mismatches = 0;
            io.commanded = {};
            io.rendered.stop();
            io.settle_reference = {};
            io.settle_since = now;
            io.last_fresh_command = now;
            if (io.link->hasArm()) {
                io.arm_sequence = send(LinkRequest::Arm, CoilCurrents_A{});
                io.arm_deadline = now + options_.arm_timeout;
                io.arm_last_sent = now;
            } else {
                send(LinkRequest::SetCurrents, CoilCurrents_A{});
                io.armed = true;
                armed_.store(true);
                {
                    const std::lock_guard lock(mutex_);
                    status_.armed = true;
                    status_.message =
                        replies == ReplyModel::None
                            ? "armed, unconfirmed (main2 never replies; the host is the only "
                              "watchdog)"
                            : "armed (SerialTransfer: the host is the only watchdog)";
                }
                finishArm({});
            }
        }
        if (io.arm_sequence) {
            if (now >= io.arm_deadline) {
                finishArm(makeError(ErrorCategory::Timeout,
                                    "the amplifier did not acknowledge ARM within " +
                                        std::to_string(options_.arm_timeout.count()) + " ms"));
            } else if (now - io.arm_last_sent >= kRetryPeriod) {
                io.arm_sequence = send(LinkRequest::Arm, CoilCurrents_A{});  // ARM is idempotent
                io.arm_last_sent = now;
            }
        }

        // 3. Commands and the heartbeat, while the commands are fresh.
        if (have_currents || have_waveform)
            io.last_fresh_command = now;
        if (io.armed && now - io.last_fresh_command > options_.command_lifetime) {
            const auto silent =
                std::chrono::duration_cast<milliseconds>(now - io.last_fresh_command);
            wireSafeStop(bit(CoilFault::StaleCommand),
                         "no fresh command from the loop for " + std::to_string(silent.count()) +
                             " ms (a command lives " +
                             std::to_string(options_.command_lifetime.count()) +
                             " ms): coils commanded to zero; arm again to continue");
        }
        if (io.armed && have_currents) {
            io.commanded = new_currents;
            // After a waveform the coils come from wherever it had turned them: let them settle.
            const bool ends_a_waveform = io.rendered.playing();
            send(LinkRequest::SetCurrents, io.commanded);
            if (ends_a_waveform)
                io.settle_since = now;
            for (std::size_t i = 0; i < kCoilCount; ++i) {
                if (std::abs(io.commanded[i] - io.settle_reference[i]) >
                    options_.mismatch_abs_A / 2) {
                    io.settle_reference = io.commanded;
                    io.settle_since = now;
                    break;
                }
            }
            const std::lock_guard lock(mutex_);
            status_.commanded_A = io.commanded;
        }
        if (io.armed && have_waveform)
            sendWaveform(new_waveform, now);
        now = SteadyClock::now();
        if (io.armed && now - io.last_command >= options_.command_period) {
            send(io.link->keepAlive(), io.commanded);
        }

        // 4. Status polls (and explicit round trips).
        if (query_ticket != 0 || now - io.last_status_request >= options_.status_period) {
            if (query_ticket != 0)
                io.handled_query = query_ticket;
            if (replies == ReplyModel::PerRequest) {
                const std::uint16_t seq = send(LinkRequest::StatusRequest, io.commanded);
                io.status_sequence = seq;
                if (query_ticket != 0)
                    io.query_sequence = seq;
            } else {
                if (!io.armed)
                    send(LinkRequest::Disarm, CoilCurrents_A{});  // zeros, again: no watchdog
                if (query_ticket != 0 && replies == ReplyModel::StatusStream)
                    io.query_any_status = true;  // its next streamed status answers
                else if (query_ticket != 0)
                    finishQuery(makeError(ErrorCategory::InvalidArgument,
                                          "the main2 firmware never replies: no status to query"));
            }
            io.last_status_request = now;
        }

        // 5. Replies.
        pump(kReadSlice);
        if (io.disconnected)
            break;
        now = SteadyClock::now();
        if (!io.events.empty())
            io.first_unanswered.reset();
        for (const LinkEvent& e : io.events) {
            switch (e.kind) {
                case LinkEvent::Kind::HelloReply:
                    break;
                case LinkEvent::Kind::Ack:
                    if (e.about == v1::MessageType::SetWaveform && io.waveform_sequence &&
                        e.sequence == *io.waveform_sequence)
                        io.rendered.acknowledged(now);
                    if (io.arm_sequence && e.about == v1::MessageType::Arm &&
                        e.sequence == *io.arm_sequence) {
                        io.armed = true;
                        io.armed_at_sequence = e.sequence;
                        // The loop's commands are refused until now: the command lifetime
                        // counts from the confirmation, however long the amplifier took.
                        io.last_fresh_command = now;
                        io.settle_since = now;
                        armed_.store(true);
                        {
                            const std::lock_guard lock(mutex_);
                            status_.armed = true;
                            status_.commanded_A = {};
                            status_.message = "armed";
                        }
                        finishArm({});
                    }
                    break;
                case LinkEvent::Kind::Nack:
                    if (io.arm_sequence && e.about == v1::MessageType::Arm &&
                        e.sequence == *io.arm_sequence) {
                        finishArm(makeError(ErrorCategory::Protocol,
                                            std::string("the amplifier refused to arm: ") +
                                                v1::toString(e.reason)));
                    } else if (e.about == v1::MessageType::SetWaveform &&
                               e.reason == v1::NackReason::UnknownType) {
                        // An old amplifier: it keeps what it was doing; the loop samples the
                        // field from its next frame on (rendersWaveforms() is false now).
                        io.rendered.stop();
                        waveformUnknownToTheAmplifier();
                    } else if (io.armed && e.about == v1::MessageType::SetWaveform &&
                               static_cast<std::int16_t>(e.sequence - io.armed_at_sequence) > 0) {
                        wireSafeStop(bit(CoilFault::ProtocolError),
                                     std::string("the amplifier refused a waveform (") +
                                         v1::toString(e.reason) +
                                         "): coils commanded to zero; arm again to continue");
                    } else if (io.armed && e.about == v1::MessageType::SetCurrents &&
                               static_cast<std::int16_t>(e.sequence - io.armed_at_sequence) > 0) {
                        wireSafeStop(bit(CoilFault::ProtocolError),
                                     std::string("the amplifier refused a current command (") +
                                         v1::toString(e.reason) +
                                         "): coils commanded to zero; arm again to continue");
                    }
                    break;
                case LinkEvent::Kind::Status: {
                    io.last_status = now;
                    {
                        const std::lock_guard lock(mutex_);
                        status_.measured_A = e.measured_A;
                        status_.temperature_C = e.temperature_C;
                        status_.fault_flags |= e.fault_flags;
                    }
                    const bool answers_query =
                        io.query_any_status ||
                        (io.query_sequence && e.sequence == *io.query_sequence);
                    const bool after_arm =
                        static_cast<std::int16_t>(e.sequence - io.armed_at_sequence) > 0;
                    if (io.armed && e.fault_flags != 0) {
                        wireSafeStop(e.fault_flags,
                                     "the amplifier reports a fault (flags " +
                                         describeFaultFlags(e.fault_flags) +
                                         "): coils commanded to zero; fix it, then arm again");
                    } else if (io.armed && e.armed && !*e.armed && after_arm) {
                        wireSafeStop(bit(CoilFault::WatchdogExpired),
                                     "the amplifier disarmed by itself (its watchdog?): coils "
                                     "commanded to zero; arm again to continue");
                    } else if (io.armed && now - io.settle_since >= options_.mismatch_settle &&
                               (!io.rendered.playing() || e.sequence == io.status_sequence)) {
                        const Expectation x = expectation(e.sequence, e.measured_A, now);
                        std::optional<std::size_t> bad;
                        for (std::size_t i = 0; i < kCoilCount && !bad; ++i) {
                            const double tol = options_.mismatch_abs_A +
                                               options_.mismatch_rel * std::abs(x.current_A[i]) +
                                               x.spread_A[i];
                            if (std::abs(e.measured_A[i] - x.current_A[i]) > tol)
                                bad = i;
                        }
                        io.mismatches = bad ? io.mismatches + 1 : 0;
                        if (bad && io.mismatches >= options_.mismatch_consecutive) {
                            wireSafeStop(bit(CoilFault::OpenOrShortedCoil),
                                         "coil " + std::to_string(*bad + 1) + " measures " +
                                             formatAmps(e.measured_A[*bad]) + " for " +
                                             formatAmps(x.current_A[*bad]) +
                                             " commanded: open or shorted coil" +
                                             (isSerialTransfer(protocol_)
                                                  ? ", or coils.full_scale_A not the board's"
                                                  : "") +
                                             "? Coils commanded to zero; check the wiring, "
                                             "then arm again");
                        }
                    }
                    if (answers_query)
                        finishQuery({});
                    break;
                }
            }
        }
        publishErrors();

        // 6. Silence: a request unanswered (v1), or a status stream that stopped.
        if (replies == ReplyModel::StatusStream && now - io.last_status > options_.status_timeout) {
            io.last_status = now;  // once per timeout while it stays silent
            const bool was_armed = io.armed;
            wireSafeStop(bit(CoilFault::LinkLost),
                         "no status from the firmware for " +
                             std::to_string(options_.status_timeout.count()) +
                             " ms (it sends one every 20 ms)" +
                             (was_armed ? ": coils commanded to zero" : "") +
                             "; check power and cable, then arm again");
            if (io.query_any_status)
                finishQuery(makeError(ErrorCategory::Timeout, "the status stream stopped"));
        }
        if (io.first_unanswered && now - *io.first_unanswered > options_.reply_timeout) {
            io.first_unanswered.reset();
            const bool was_armed = io.armed;
            wireSafeStop(bit(CoilFault::LinkLost),
                         "the amplifier stopped answering for " +
                             std::to_string(options_.reply_timeout.count()) + " ms" +
                             (was_armed ? ": coils commanded to zero" : "") +
                             "; check power and cable, then arm again");
            if (io.query_sequence || io.query_any_status) {
                finishQuery(makeError(ErrorCategory::Timeout, "the amplifier stopped answering"));
            }
        }
    }
}

}  // namespace microsteer::coils
