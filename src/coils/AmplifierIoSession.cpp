#include "AmplifierIoSession.h"

#include <cmath>

#include "AmpsText.h"
#include "IoWakeup.h"
#include "SerialTransferLink.h"
#include "V1Link.h"
#include "microsteer/coils/CoilFaultText.h"
#include "microsteer/core/ThreadPriority.h"

namespace microsteer::coils {

namespace {

using std::chrono::milliseconds;
constexpr milliseconds kReadSlice{1};      // the I/O loop's period when nothing arrives
constexpr milliseconds kRetryPeriod{150};  // HELLO / ARM resend while unanswered

std::uint32_t bit(CoilFault f) {
    return static_cast<std::uint32_t>(f);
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

// Whether a reply with `sequence` answers a request sent after the ARM acknowledged at
// `armed_at` (sequence numbers wrap).
bool afterArm(std::uint16_t sequence, std::uint16_t armed_at) {
    return static_cast<std::int16_t>(sequence - armed_at) > 0;
}

}  // namespace

AmplifierIoSession::AmplifierIoSession(AmplifierDriver& driver)
    : driver_(driver), options_(driver.options_) {}

void AmplifierIoSession::run() {
    if (options_.io_thread_priority > 0) {
        const ThreadPriorityReport r = requestRealtimePriorityForThisThread(
            options_.io_thread_priority, "amplifier I/O thread");
        const std::lock_guard lock(driver_.mutex_);
        driver_.io_thread_scheduling_ = r.text;
    }
    while (state_ != AmplifierIoState::Stopped) {
        switch (state_) {
            case AmplifierIoState::Connecting:
                state_ = connect();
                break;
            case AmplifierIoState::Disarmed:
            case AmplifierIoState::Fault:
                state_ = serviceDisarmed();
                break;
            case AmplifierIoState::Armed:
                state_ = serviceArmed();
                break;
            case AmplifierIoState::Stopped:
                break;
        }
        driver_.io_state_.store(state_);
    }
}

// ---- Connecting ----

AmplifierIoState AmplifierIoSession::connect() {
    link_ = makeLink(driver_.protocol_, driver_.layout_, options_.full_scale_A);
    replies_ = link_->replyModel();
    if (std::optional<Error> e =
            link_->configurationError("the amplifier on " + driver_.description_)) {
        finishConnection(*e);
        return AmplifierIoState::Stopped;
    }
    auto transport = driver_.factory_();
    if (!transport.ok()) {
        onDisconnected(transport.error());
        return AmplifierIoState::Stopped;
    }
    transport_ = std::move(transport.value());
    const AmplifierIoState next = replies_ == ReplyModel::None ? connectUnanswered() : handshake();
    last_status_ = SteadyClock::now();
    seen_stop_ = driver_.stop_generation_.load();  // nothing was armed before: no stop to send
    return next;
}

// main2 never answers, so a command of zeros on an open port is all there is.
AmplifierIoState AmplifierIoSession::connectUnanswered() {
    send(LinkRequest::Disarm, CoilCurrents_A{});
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.message = link_->connectedMessage(transport_->describe());
    }
    finishConnection(
        disconnected_ ? std::optional<Error>(makeError(ErrorCategory::Disconnected,
                                                       "the port closed during the first command"))
                      : std::nullopt);
    return disconnected_ ? AmplifierIoState::Stopped : AmplifierIoState::Disarmed;
}

// HELLO for v1; main_new_arduino's status stream must have begun (zeros meanwhile).
AmplifierIoState AmplifierIoSession::handshake() {
    const LinkRequest hello = link_->hasHandshake() ? LinkRequest::Hello : LinkRequest::Disarm;
    const SteadyTime deadline = SteadyClock::now() + options_.handshake_timeout;
    SteadyTime last_sent{};
    while (!disconnected_ && !driver_.exit_.load()) {
        const SteadyTime now = SteadyClock::now();
        if (now >= deadline) {
            finishConnection(makeError(
                ErrorCategory::Timeout,
                "no " + std::string(link_->hasHandshake() ? "HELLO reply" : "reply") +
                    " from the amplifier on " + transport_->describe() + " (" + link_->name() +
                    ") within " + std::to_string(options_.handshake_timeout.count()) +
                    " ms: is it powered, is it the right port, protocol and baud?"));
            return AmplifierIoState::Stopped;
        }
        if (now - last_sent >= kRetryPeriod) {
            send(hello, CoilCurrents_A{});
            last_sent = now;
        }
        pump(kReadSlice);
        bool done = false;
        for (const LinkEvent& e : events_) {
            const Result<bool> r = handshakeEvent(e);
            if (!r) {
                finishConnection(r.error());  // nothing armed, nothing sent but HELLO
                return AmplifierIoState::Stopped;
            }
            done = done || r.value();
        }
        if (done) {
            first_unanswered_.reset();
            finishConnection(std::nullopt);
            return AmplifierIoState::Disarmed;
        }
    }
    return AmplifierIoState::Stopped;
}

Result<bool> AmplifierIoSession::handshakeEvent(const LinkEvent& e) {
    if (link_->hasHandshake() && e.kind == LinkEvent::Kind::HelloReply) {
        if (Result<void> ok = driver_.acceptHello(*e.hello, transport_->describe()); !ok)
            return ok.error();
        return true;
    }
    if (!link_->hasHandshake() && e.kind == LinkEvent::Kind::Status) {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.measured_A = e.measured_A;
        driver_.status_.message = link_->connectedMessage(transport_->describe());
        return true;
    }
    return false;
}

// ---- Disarmed, Fault and Armed: one pass of the service loop each ----

AmplifierIoState AmplifierIoSession::serviceDisarmed() {
    const SteadyTime now = SteadyClock::now();
    if (!serviceStop())
        return AmplifierIoState::Stopped;
    // Taken (and dropped) here too: a command queued before a stop never follows a re-arm.
    const Requests requests = takeRequests();
    serviceArmRequest(requests, now);
    serviceArmReply(now);
    pollStatus(requests.query_ticket, SteadyClock::now());
    serviceReplies();
    return state_;
}

AmplifierIoState AmplifierIoSession::serviceArmed() {
    const SteadyTime now = SteadyClock::now();
    if (!serviceStop())
        return AmplifierIoState::Stopped;
    const Requests requests = takeRequests();
    serviceArmRequest(requests, now);  // a re-arm: ARM again, armed meanwhile
    serviceArmReply(now);
    if (armed())
        serviceCommands(requests, now);
    pollStatus(requests.query_ticket, SteadyClock::now());
    serviceReplies();
    return state_;
}

bool AmplifierIoSession::serviceStop() {
    if (const std::uint64_t g = driver_.stop_generation_.load(); g != seen_stop_) {
        seen_stop_ = g;
        wireSafeStop(0,
                     armed() || arm_sequence_ ? "stopped: coils commanded to zero" : std::string{});
    }
    return !driver_.exit_.load();
}

AmplifierIoSession::Requests AmplifierIoSession::takeRequests() {
    Requests r;
    const std::lock_guard lock(driver_.mutex_);
    if (driver_.arm_requested_ > handled_arm_) {
        r.arm_ticket = driver_.arm_requested_;
        r.arm_cancelled = driver_.arm_stop_generation_ != driver_.stop_generation_.load();
    }
    if (driver_.query_requested_ > handled_query_)
        r.query_ticket = driver_.query_requested_;
    if (driver_.currents_pending_) {
        r.currents = driver_.pending_currents_;
        driver_.currents_pending_ = false;
    }
    if (driver_.waveform_pending_) {
        r.waveform = driver_.pending_waveform_;
        driver_.waveform_pending_ = false;
    }
    return r;
}

void AmplifierIoSession::serviceArmRequest(const Requests& requests, SteadyTime now) {
    if (requests.arm_ticket == 0)
        return;
    handled_arm_ = requests.arm_ticket;
    if (requests.arm_cancelled) {
        finishArm(makeError(ErrorCategory::Transient,
                            "arming cancelled: the coils were stopped before ARM went out"));
        return;
    }
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.fault_flags = 0;  // arming is the explicit acknowledgement of faults
        driver_.status_.message = "arming";
    }
    if (state_ == AmplifierIoState::Fault)
        state_ = AmplifierIoState::Disarmed;
    mismatches_ = 0;
    commanded_ = {};
    rendered_.stop();
    settle_reference_ = {};
    settle_since_ = now;
    last_fresh_command_ = now;
    if (link_->hasArm()) {
        arm_sequence_ = send(LinkRequest::Arm, CoilCurrents_A{});
        arm_deadline_ = now + options_.arm_timeout;
        arm_last_sent_ = now;
        return;
    }
    const std::uint16_t sequence = send(LinkRequest::SetCurrents, CoilCurrents_A{});
    if (disconnected_)
        return;
    enterArmed(sequence, now, link_->armedMessage());
}

void AmplifierIoSession::serviceArmReply(SteadyTime now) {
    if (!arm_sequence_)
        return;
    if (now >= arm_deadline_) {
        finishArm(makeError(ErrorCategory::Timeout,
                            "the amplifier did not acknowledge ARM within " +
                                std::to_string(options_.arm_timeout.count()) + " ms"));
    } else if (now - arm_last_sent_ >= kRetryPeriod) {
        arm_sequence_ = send(LinkRequest::Arm, CoilCurrents_A{});  // ARM is idempotent
        arm_last_sent_ = now;
    }
}

// Commands and the keep-alive, while the commands are fresh.
void AmplifierIoSession::serviceCommands(const Requests& requests, SteadyTime now) {
    if (requests.currents || requests.waveform)
        last_fresh_command_ = now;
    if (now - last_fresh_command_ > options_.command_lifetime) {
        const auto silent = std::chrono::duration_cast<milliseconds>(now - last_fresh_command_);
        wireSafeStop(bit(CoilFault::StaleCommand),
                     "no fresh command from the loop for " + std::to_string(silent.count()) +
                         " ms (a command lives " +
                         std::to_string(options_.command_lifetime.count()) +
                         " ms): coils commanded to zero; arm again to continue");
        return;
    }
    if (requests.currents)
        sendCurrents(*requests.currents, now);
    if (armed() && requests.waveform)
        sendWaveform(*requests.waveform, now);
    if (armed() && SteadyClock::now() - last_command_ >= options_.command_period)
        send(link_->keepAlive(), commanded_);
}

void AmplifierIoSession::sendCurrents(const CoilCurrents_A& currents, SteadyTime now) {
    commanded_ = currents;
    // After a waveform the coils come from wherever it had turned them: let them settle.
    const bool ends_a_waveform = rendered_.playing();
    send(LinkRequest::SetCurrents, commanded_);
    if (ends_a_waveform)
        settle_since_ = now;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        if (std::abs(commanded_[i] - settle_reference_[i]) > options_.mismatch_abs_A / 2) {
            settle_reference_ = commanded_;
            settle_since_ = now;
            break;
        }
    }
    const std::lock_guard lock(driver_.mutex_);
    driver_.status_.commanded_A = commanded_;
}

// A waveform goes on the wire only when it differs from the one playing: the same one again
// is a refresh (last_fresh_command_), and the keep-alive keeps the amplifier fed.
void AmplifierIoSession::sendWaveform(const CoilWaveform_A& waveform, SteadyTime now) {
    if (rendered_.playing() && *rendered_.waveform() == waveform)
        return;
    if (movesTheCoils(rendered_.waveform(), waveform, options_.mismatch_abs_A / 2)) {
        settle_since_ = now;
        mismatches_ = 0;
    }
    link_->stageWaveform(waveform);
    waveform_sequence_ = send(LinkRequest::SetWaveform, CoilCurrents_A{});
    // commanded_ stays the last SET_CURRENTS: what an amplifier that refuses this waveform
    // keeps doing.
    rendered_.sent(waveform, SteadyClock::now());
}

// Status polls (and explicit round trips).
void AmplifierIoSession::pollStatus(std::uint64_t query_ticket, SteadyTime now) {
    if (query_ticket == 0 && now - last_status_request_ < options_.status_period)
        return;
    if (query_ticket != 0)
        handled_query_ = query_ticket;
    if (replies_ == ReplyModel::PerRequest) {
        const std::uint16_t seq = send(LinkRequest::StatusRequest, commanded_);
        status_sequence_ = seq;
        if (query_ticket != 0)
            query_sequence_ = seq;
    } else {
        if (!armed())
            send(LinkRequest::Disarm, CoilCurrents_A{});  // zeros, again: no watchdog
        if (query_ticket != 0 && replies_ == ReplyModel::StatusStream)
            query_any_status_ = true;  // its next streamed status answers
        else if (query_ticket != 0)
            finishQuery(makeError(ErrorCategory::InvalidArgument,
                                  "the main2 firmware never replies: no status to query"));
    }
    last_status_request_ = now;
}

void AmplifierIoSession::serviceReplies() {
    pump(kReadSlice);
    if (disconnected_)
        return;
    const SteadyTime now = SteadyClock::now();
    if (!events_.empty())
        first_unanswered_.reset();
    for (const LinkEvent& e : events_) {
        switch (e.kind) {
            case LinkEvent::Kind::HelloReply:
                break;
            case LinkEvent::Kind::Ack:
                onAck(e, now);
                break;
            case LinkEvent::Kind::Nack:
                onNack(e);
                break;
            case LinkEvent::Kind::Status:
                onStatus(e, now);
                break;
        }
    }
    publishErrors();
    checkSilence(now);
}

void AmplifierIoSession::onAck(const LinkEvent& e, SteadyTime now) {
    if (e.about == v1::MessageType::SetWaveform && waveform_sequence_ &&
        e.sequence == *waveform_sequence_)
        rendered_.acknowledged(now);
    if (arm_sequence_ && e.about == v1::MessageType::Arm && e.sequence == *arm_sequence_)
        enterArmed(e.sequence, now, link_->armedMessage());
}

void AmplifierIoSession::onNack(const LinkEvent& e) {
    if (arm_sequence_ && e.about == v1::MessageType::Arm && e.sequence == *arm_sequence_) {
        finishArm(makeError(ErrorCategory::Protocol, std::string("the amplifier refused to arm: ") +
                                                         v1::toString(e.reason)));
    } else if (e.about == v1::MessageType::SetWaveform && e.reason == v1::NackReason::UnknownType) {
        // An old amplifier: it keeps what it was doing; the loop samples the field from its
        // next frame on (rendersWaveforms() is false now).
        rendered_.stop();
        driver_.waveformUnknownToTheAmplifier();
    } else if (armed() && e.about == v1::MessageType::SetWaveform &&
               afterArm(e.sequence, armed_at_sequence_)) {
        wireSafeStop(bit(CoilFault::ProtocolError),
                     std::string("the amplifier refused a waveform (") + v1::toString(e.reason) +
                         "): coils commanded to zero; arm again to continue");
    } else if (armed() && e.about == v1::MessageType::SetCurrents &&
               afterArm(e.sequence, armed_at_sequence_)) {
        wireSafeStop(bit(CoilFault::ProtocolError),
                     std::string("the amplifier refused a current command (") +
                         v1::toString(e.reason) +
                         "): coils commanded to zero; arm again to continue");
    }
}

void AmplifierIoSession::onStatus(const LinkEvent& e, SteadyTime now) {
    last_status_ = now;
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.measured_A = e.measured_A;
        driver_.status_.temperature_C = e.temperature_C;
        driver_.status_.fault_flags |= e.fault_flags;
    }
    const bool answers_query =
        query_any_status_ || (query_sequence_ && e.sequence == *query_sequence_);
    if (armed() && e.fault_flags != 0) {
        wireSafeStop(e.fault_flags, "the amplifier reports a fault (flags " +
                                        describeFaultFlags(e.fault_flags) +
                                        "): coils commanded to zero; fix it, then arm again");
    } else if (armed() && e.armed && !*e.armed && afterArm(e.sequence, armed_at_sequence_)) {
        wireSafeStop(bit(CoilFault::WatchdogExpired),
                     "the amplifier disarmed by itself (its watchdog?): coils commanded to zero; "
                     "arm again to continue");
    } else if (armed() && now - settle_since_ >= options_.mismatch_settle &&
               (!rendered_.playing() || e.sequence == status_sequence_)) {
        checkCoils(e, now);
    }
    if (answers_query)
        finishQuery({});
}

void AmplifierIoSession::checkCoils(const LinkEvent& e, SteadyTime now) {
    const RenderedWaveform::Expectation x = expectation(e.sequence, e.measured_A, now);
    std::optional<std::size_t> bad;
    for (std::size_t i = 0; i < kCoilCount && !bad; ++i) {
        const double tol = options_.mismatch_abs_A +
                           options_.mismatch_rel * std::abs(x.current_A[i]) + x.spread_A[i];
        if (std::abs(e.measured_A[i] - x.current_A[i]) > tol)
            bad = i;
    }
    mismatches_ = bad ? mismatches_ + 1 : 0;
    if (!bad || mismatches_ < options_.mismatch_consecutive)
        return;
    wireSafeStop(bit(CoilFault::OpenOrShortedCoil),
                 "coil " + std::to_string(*bad + 1) + " measures " +
                     formatAmps(e.measured_A[*bad]) + " for " + formatAmps(x.current_A[*bad]) +
                     " commanded: open or shorted coil" + link_->mismatchCauses() +
                     "? Coils commanded to zero; check the wiring, then arm again");
}

// Silence: a request unanswered (v1), or a status stream that stopped.
void AmplifierIoSession::checkSilence(SteadyTime now) {
    if (replies_ == ReplyModel::StatusStream && now - last_status_ > options_.status_timeout) {
        last_status_ = now;  // once per timeout while it stays silent
        const bool was_armed = armed();
        wireSafeStop(bit(CoilFault::LinkLost), "no status from the firmware for " +
                                                   std::to_string(options_.status_timeout.count()) +
                                                   " ms (it sends one every 20 ms)" +
                                                   (was_armed ? ": coils commanded to zero" : "") +
                                                   "; check power and cable, then arm again");
        if (query_any_status_)
            finishQuery(makeError(ErrorCategory::Timeout, "the status stream stopped"));
    }
    if (first_unanswered_ && now - *first_unanswered_ > options_.reply_timeout) {
        first_unanswered_.reset();
        const bool was_armed = armed();
        wireSafeStop(bit(CoilFault::LinkLost), "the amplifier stopped answering for " +
                                                   std::to_string(options_.reply_timeout.count()) +
                                                   " ms" +
                                                   (was_armed ? ": coils commanded to zero" : "") +
                                                   "; check power and cable, then arm again");
        if (query_sequence_ || query_any_status_)
            finishQuery(makeError(ErrorCategory::Timeout, "the amplifier stopped answering"));
    }
}

// ---- Transitions ----

void AmplifierIoSession::enterArmed(std::uint16_t at_sequence, SteadyTime now,
                                    const std::string& message) {
    state_ = AmplifierIoState::Armed;
    armed_at_sequence_ = at_sequence;
    // The loop's commands are refused until now: the command lifetime counts from the
    // confirmation, however long the amplifier took.
    last_fresh_command_ = now;
    settle_since_ = now;
    driver_.armed_.store(true);
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.armed = true;
        driver_.status_.commanded_A = {};
        driver_.status_.message = message;
    }
    finishArm({});
}

void AmplifierIoSession::wireSafeStop(std::uint32_t fault, const std::string& why) {
    const bool was_armed = armed();
    if (state_ != AmplifierIoState::Stopped) {
        state_ = fault != 0 || state_ == AmplifierIoState::Fault ? AmplifierIoState::Fault
                                                                 : AmplifierIoState::Disarmed;
    }
    driver_.armed_.store(false);
    commanded_ = {};
    // The state first: a stalled port can hold each write for write_timeout, and nobody may
    // read "armed" meanwhile. Then zeros and DISARM.
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.currents_pending_ = false;
        driver_.waveform_pending_ = false;
        driver_.status_.armed = false;
        driver_.status_.commanded_A = {};
        driver_.status_.fault_flags |= fault;
        if (!why.empty())
            driver_.status_.message = why;
    }
    // Without ARM on the wire, DISARM is itself a command of zeros.
    if (was_armed && link_->hasArm())
        send(LinkRequest::SetCurrents, CoilCurrents_A{});
    send(LinkRequest::Disarm, CoilCurrents_A{});
    if (arm_sequence_)
        finishArm(makeError(ErrorCategory::Transient, "arming interrupted: " + why));
}

void AmplifierIoSession::onDisconnected(const Error& e) {
    disconnected_ = true;
    state_ = AmplifierIoState::Stopped;
    driver_.armed_.store(false);
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.connected = false;
        driver_.status_.armed = false;
        driver_.status_.commanded_A = {};
        driver_.status_.fault_flags |= bit(CoilFault::LinkLost);
        driver_.status_.message = "amplifier disconnected: " + e.message;
    }
    finishConnection(e);
    {
        // Anyone waiting in arm() or queryStatus() gets the reason at once.
        const std::lock_guard lock(driver_.mutex_);
        handled_arm_ = driver_.arm_requested_;
        handled_query_ = driver_.query_requested_;
    }
    finishArm(e);
    finishQuery(e);
}

// ---- The wire and the callers ----

// Sends one request; nothing once the transport is gone. Returns the sequence number used.
std::uint16_t AmplifierIoSession::send(LinkRequest request, const CoilCurrents_A& currents) {
    if (disconnected_)
        return 0;
    out_.clear();
    const std::uint16_t seq = link_->encode(request, currents, out_);
    if (out_.empty())
        return seq;
    const auto w = transport_->write(out_, options_.write_timeout);
    const SteadyTime now = SteadyClock::now();
    if (!w.ok()) {
        if (w.error().category == ErrorCategory::Disconnected) {
            onDisconnected(w.error());
            return seq;
        }
        ++transport_errors_;
        // A device that does not take bytes is as silent as one that does not answer.
        if (!first_unanswered_)
            first_unanswered_ = now;
        return seq;
    }
    if (link_->expectsReply(request) && !first_unanswered_)
        first_unanswered_ = now;
    if (request == LinkRequest::SetCurrents || request == LinkRequest::Heartbeat ||
        request == LinkRequest::SetWaveform) {
        last_command_ = now;
    }
    // Either replaces a playing waveform on the amplifier (and so does its refusal of
    // SET_CURRENTS, which latches a fault here).
    if (request == LinkRequest::SetCurrents || request == LinkRequest::Disarm)
        rendered_.stop();
    return seq;
}

void AmplifierIoSession::pump(milliseconds slice) {
    events_.clear();  // a failed read has no events: none of the previous read's again
    const auto r = transport_->readOrWake(buffer_, slice, driver_.wakeup_->fd());
    driver_.wakeup_->drain();  // whatever woke it is looked at on this pass
    if (!r.ok()) {
        if (r.error().category == ErrorCategory::Disconnected)
            onDisconnected(r.error());
        else
            ++transport_errors_;
        return;
    }
    if (*r > 0)
        link_->decode(std::span(buffer_.data(), *r), events_);
}

// What a STATUS should measure: the static command, or what the amplifier renders of its
// waveform between that STATUS's request and its reply (with the phase it cannot know).
RenderedWaveform::Expectation AmplifierIoSession::expectation(std::uint16_t status_sequence,
                                                              const CoilCurrents_A& measured_A,
                                                              SteadyTime now) {
    using Expectation = RenderedWaveform::Expectation;
    Expectation x{commanded_, {}};
    if (!rendered_.playing())
        return x;
    if (link_->waveformPhaseFromMeasurement()) {
        // The board's phase is its own clock's: take the one this status shows.
        x = RenderedWaveform::atMeasuredPhase(*rendered_.waveform(), measured_A);
        const std::lock_guard lock(driver_.mutex_);
        driver_.status_.commanded_A = x.current_A;
        return x;
    }
    const std::optional<Expectation> r = status_sequence == status_sequence_
                                             ? rendered_.expected(last_status_request_, now)
                                             : std::nullopt;
    if (!r) {
        // Not yet acknowledged: nothing is known of its phase, so only its envelope.
        for (std::size_t i = 0; i < kCoilCount; ++i) {
            x.current_A[i] = rendered_.waveform()->bias_A[i];
            x.spread_A[i] = rendered_.waveform()->peak_A(i);
        }
        return x;
    }
    const std::lock_guard lock(driver_.mutex_);
    driver_.status_.commanded_A = r->current_A;
    return *r;
}

void AmplifierIoSession::finishConnection(std::optional<Error> error) {
    {
        const std::lock_guard lock(driver_.mutex_);
        if (driver_.connection_ != AmplifierDriver::Connection::Connecting)
            return;
        if (error) {
            driver_.connection_ = AmplifierDriver::Connection::Failed;
            driver_.connection_error_ = *error;
            driver_.status_.connected = false;
            driver_.status_.fault_flags |= bit(CoilFault::LinkLost);
            driver_.status_.message = error->message;
        } else {
            driver_.connection_ = AmplifierDriver::Connection::Connected;
            driver_.status_.connected = true;
        }
    }
    driver_.result_cv_.notify_all();
}

void AmplifierIoSession::finishArm(Result<void> result) {
    arm_sequence_.reset();
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.arm_done_ = handled_arm_;
        driver_.arm_result_ = std::move(result);
    }
    driver_.result_cv_.notify_all();
}

void AmplifierIoSession::finishQuery(Result<void> result) {
    query_sequence_.reset();
    query_any_status_ = false;
    {
        const std::lock_guard lock(driver_.mutex_);
        driver_.query_done_ = handled_query_;
        driver_.query_result_ = std::move(result);
    }
    driver_.result_cv_.notify_all();
}

void AmplifierIoSession::publishErrors() {
    const std::lock_guard lock(driver_.mutex_);
    driver_.status_.errors_counted = link_->errors() + transport_errors_;
}

}  // namespace microsteer::coils
