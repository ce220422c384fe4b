#include "microsteer/coils/AmplifierDriver.h"

#include <cmath>

#include "AmplifierHello.h"
#include "AmplifierIoSession.h"
#include "AmpsText.h"
#include "IoWakeup.h"
#include "SerialTransferLink.h"

namespace microsteer::coils {

namespace {

using std::chrono::milliseconds;

Error notArmed() {
    return makeError(ErrorCategory::InvalidArgument,
                     "coils are not armed: arm them first (after a fault or an emergency "
                     "stop, arming is the explicit way back)");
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

const char* toString(AmplifierIoState state) {
    switch (state) {
        case AmplifierIoState::Connecting:
            return "connecting";
        case AmplifierIoState::Disarmed:
            return "disarmed";
        case AmplifierIoState::Armed:
            return "armed";
        case AmplifierIoState::Fault:
            return "fault";
        case AmplifierIoState::Stopped:
            return "stopped";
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
    thread_ = std::thread([this] { AmplifierIoSession(*this).run(); });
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

}  // namespace microsteer::coils
