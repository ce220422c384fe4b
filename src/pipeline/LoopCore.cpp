#include "microsteer/pipeline/LoopCore.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "microsteer/coils/CoilFaultText.h"
#include "microsteer/control/GoalCheck.h"
#include "microsteer/core/Angles.h"
#include "microsteer/pipeline/TrackerSettingsFor.h"

namespace microsteer::pipeline {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
    using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

const char* modeName(control::ControllerMode mode) {
    return control::toString(mode);
}

const char* phaseName(control::ControlPhase phase) {
    switch (phase) {
        case control::ControlPhase::Idle:
            return "idle";
        case control::ControlPhase::Approaching:
            return "approaching";
        case control::ControlPhase::FollowingPath:
            return "following path";
        case control::ControlPhase::Holding:
            return "holding";
        case control::ControlPhase::Done:
            return "done";
    }
    return "unknown";
}

RobotTrackState toTrackState(vision::TrackStatus status) {
    switch (status) {
        case vision::TrackStatus::NoSelection:
            return RobotTrackState::NoSelection;
        case vision::TrackStatus::Tracking:
            return RobotTrackState::Tracking;
        case vision::TrackStatus::Coasting:
            return RobotTrackState::Coasting;
        case vision::TrackStatus::Lost:
            return RobotTrackState::Lost;
    }
    return RobotTrackState::Lost;
}

// Trail length: the last few seconds at up to 60 fps.
constexpr double kTrailSeconds = 5.0;
constexpr std::size_t kTrailCapacity = static_cast<std::size_t>(kTrailSeconds * 60.0);

}  // namespace

LoopCore::LoopCore(coils::CoilDriver& coils, coils::FieldCommander field_commander,
                   ImageToLab image_to_lab, const PipelineSettings& settings,
                   FrameWatchdog frame_watchdog)
    : coils_(coils)
    , field_commander_(std::move(field_commander))
    , image_to_lab_(image_to_lab)
    , settings_(settings)
    , detector_(detectorFor(settings, image_to_lab))
    , robot_tracker_(detectorFor(settings, image_to_lab), robotTrackerFor(settings))
    , everything_tracker_(everythingTrackerFor(settings, image_to_lab))
    , controller_(settings.control)
    , field_modes_(settings.field)
    , frame_watchdog_(frame_watchdog) {
    frame_watchdog_.restart(SteadyClock::now());
    detections_.reserve(1024);
    obstacles_um_.reserve(1024);
    selection_candidates_.reserve(1024);
    trail_px_.reserve(kTrailCapacity);
    trail_capacity_ = kTrailCapacity;
    telemetry_.mode = modeName(settings.control.mode);
    telemetry_.phase = phaseName(control::ControlPhase::Idle);
    telemetry_.field_mode = toString(settings.field.mode);
}

void LoopCore::handle(const LoopCommand& command, const camera::Frame& current_frame) {
    std::visit(Overloaded{
                   [&](const SelectRobotAt& c) {
                       selectNearest(current_frame, c.point_px, c.radius_px);
                       // Another robot has another offset: forget the estimate, keep the goal.
                       controller_.reset();
                       if (has_goal_)
                           controller_.setGoal(goal_);
                   },
                   [&](const ClearSelection&) {
                       pending_selection_.reset();
                       robot_tracker_.clear();
                       trail_px_.clear();
                       setMessage("");
                   },
                   [&](const SetTarget& c) {
                       setGoal(control::Goal{c.target_um, {}}, current_frame);
                   },
                   [&](const SetPath& c) {
                       if (!c.path_um.empty())
                           setGoal(control::Goal{std::nullopt, c.path_um}, current_frame);
                   },
                   [&](const ClearGoal&) {
                       controller_.clearGoal();
                       goal_um_.reset();
                       has_goal_ = false;
                       goal_done_ = false;
                   },
                   [&](const Arm&) { requestArming(); },
                   [&](const Disarm&) {
                       events_.coils("disarm", EventSeverity::Info, "disarmed on request");
                       stopCoils();
                       armed_ = false;
                       disarmed_because_ = FieldOffReason::NotArmed;
                   },
                   [&](const UpdateControllerSettings& c) {
                       settings_.control = c.settings;
                       controller_.setSettings(c.settings);
                       telemetry_.mode = modeName(c.settings.mode);
                   },
                   [&](const UpdateDetectorSettings& c) {
                       TrackingSettings tracking = settings_.tracking;
                       tracking.detector = c.settings;
                       applyTrackingSettings(tracking);
                   },
                   [&](const UpdateTrackingSettings& c) { applyTrackingSettings(c.settings); },
                   [&](const CalibrateFrame& c) { startCalibration(c.settings); },
                   [&](const CancelFrameCalibration&) { endCalibration("cancelled"); },
                   [&](const SetCameraToCoilFrame& c) { setCameraToCoilFrame(c); },
                   [&](const SetFieldMode& c) {
                       settings_.field = c.settings;
                       field_modes_.set(c.settings, c.script);
                       telemetry_.field_mode = toString(c.settings.mode);
                   },
               },
               command);
}

// Arming never waits for the coils: the request goes out, the field stays off ("arming"), and
// each frame looks at the answer (watchArming). Coils that arm at once (the simulated ones)
// are armed before the frame steers, as when arm() blocked.
void LoopCore::requestArming() {
    coils_.requestArm();
    arming_ = true;
    watchArming();
    if (arming_) {
        setMessage("arming: waiting for the coils to confirm");
        events_.coils("arm", EventSeverity::Info,
                      "arm requested: waiting for the coils to confirm");
    }
}

void LoopCore::watchArming() {
    if (!arming_)
        return;
    const coils::ArmProgress progress = coils_.armProgress();
    switch (progress.state) {
        case coils::ArmState::Pending:
            return;
        case coils::ArmState::Armed:
            arming_ = false;
            becomeArmed();
            return;
        case coils::ArmState::Failed:
            armingFailed(progress.failure.message);
            return;
        case coils::ArmState::None:
            armingFailed("arming cancelled: the coils were stopped before they confirmed");
            return;
    }
}

void LoopCore::abandonArming(std::string_view why) {
    if (arming_)
        armingFailed(std::string(why));
}

void LoopCore::becomeArmed() {
    events_.coils("arm", EventSeverity::Info, "armed");
    events_.fieldOff();  // a new limited stretch starts from here
    armed_ = true;
    disarmed_because_ = FieldOffReason::NotArmed;
    handedness_.reset();
    last_command_source_time_s_.reset();
    // Arming is the explicit acknowledgement of the fault. A camera still stalled fails again
    // at the watchdog's next look.
    fault_.reset();
    stalled_ = false;
    field_modes_.stopped();  // a script plays again from its start
    setMessage("");
}

// Refused, unanswered or interrupted: the field stays off. Coils that were armed before this
// request (a second Arm) are stopped, rather than left with a command nobody refreshes.
void LoopCore::armingFailed(const std::string& why) {
    arming_ = false;
    if (armed_)
        stopCoils();
    armed_ = false;
    setMessage("cannot arm the coils: " + why);
    events_.coils("arm", EventSeverity::Fault, message_);
}

// Every stop of the coils from the loop also cancels a pending arm request (the driver
// ignores a confirmation that arrives after the stop).
void LoopCore::stopCoils() noexcept {
    coils_.safeStop();
    arming_ = false;
}

void LoopCore::setGoal(control::Goal goal, const camera::Frame& current_frame) {
    // A goal outside the view cannot be reached under closed loop, and one far outside would
    // ask the path resampling for unbounded memory: refused, and the old goal is dropped too
    // (steering on towards a goal the user just replaced would surprise).
    const auto view = control::FieldOfView_um::ofImage(
        current_frame.image.cols, current_frame.image.rows, image_to_lab_.umPerPx());
    Result<void> valid = control::checkGoal(goal, view, settings_.control);
    if (valid && !controller_.setGoal(goal))
        valid = makeError(ErrorCategory::InvalidArgument, "the controller refused the goal");
    if (!valid) {
        controller_.clearGoal();
        goal_um_.reset();
        has_goal_ = false;
        goal_done_ = false;
        setMessage("goal refused: " + valid.error().message);
        return;
    }
    goal_ = std::move(goal);
    goal_um_ = goal_.path_um.empty() ? *goal_.target_um : goal_.path_um.back();
    has_goal_ = true;
    goal_done_ = false;
}

void LoopCore::applyTrackingSettings(const TrackingSettings& tracking) {
    settings_.tracking = tracking;
    const vision::DetectorSettings d = detectorFor(settings_, image_to_lab_);
    detector_ = vision::BlobDetector(d);
    // The selection survives a settings change: the new tracker starts where the old one was.
    const bool had = robot_tracker_.hasSelection();
    const PixelVec at = robot_tracker_.position_px();
    robot_tracker_ = vision::RobotTracker(d, robotTrackerFor(settings_));
    if (had)
        robot_tracker_.selectAt(at);
    detections_frame_ = ~0ULL;
}

void LoopCore::emergencyStop() noexcept {
    stopCoils();
    if (armed_)
        events_.coils("e-stop", EventSeverity::Warning, "coils at zero and disarmed");
    events_.fieldOff();
    armed_ = false;
    disarmed_because_ = FieldOffReason::EmergencyStop;
    telemetry_.armed = false;
    telemetry_.field_on = false;
    telemetry_.field_off_reason = FieldOffReason::EmergencyStop;
    telemetry_.currents_commanded_A = {};
    last_field_mT_ = {};
    message_ = "emergency stop: coils at zero; arm again to continue";
}

void LoopCore::shutdown() noexcept {
    // A latched fault stays the reason: the last snapshot must not turn it into "not armed".
    disarmBecause(fault_ ? fault_->reason : FieldOffReason::NotArmed);
}

void LoopCore::disarmBecause(FieldOffReason reason) noexcept {
    stopCoils();
    device_waveform_.reset();
    if (armed_) {
        // NotArmed here is the loop's own end (shutdown without a fault).
        const bool ended = reason == FieldOffReason::NotArmed;
        const std::string_view why =
            ended ? std::string_view("the loop stopped") : toString(reason);
        std::array<char, 96> text{};
        std::snprintf(text.data(), text.size(), "coils at zero and disarmed (%.*s)",
                      static_cast<int>(why.size()), why.data());
        events_.coils("disarm", ended ? EventSeverity::Info : EventSeverity::Warning, text.data());
    }
    events_.fieldOff();
    armed_ = false;
    disarmed_because_ = reason;
    telemetry_.armed = false;
    telemetry_.field_on = false;
    telemetry_.field_off_reason = reason;
    telemetry_.currents_commanded_A = {};
    telemetry_.field_commanded_mT = {};
    last_field_mT_ = {};
}

void LoopCore::loopFailed(std::string_view what) noexcept {
    disarmBecause(FieldOffReason::LoopFailed);  // first: nothing below may stop the zeroing
    try {
        const std::string text = "the loop failed (" + std::string(what) +
                                 "): coils at zero; restart the loop and arm again";
        setMessage(text);
        latchFault(FieldOffReason::LoopFailed, text, 0);
    } catch (...) {
        // Out of memory for the message: the coils are at zero all the same.
    }
}

void LoopCore::latchFault(FieldOffReason reason, const std::string& message, std::uint32_t flags) {
    if (fault_)
        return;  // the first fault is the cause; what follows is its consequence
    LoopFault f;
    f.reason = reason;
    f.message = message;
    f.at = SteadyClock::now();
    f.coil_fault_flags = flags;
    f.after_a_frame = seen_frame_;
    f.last_frame_sequence = telemetry_.frame_sequence;
    fault_ = std::move(f);
    events_.loop("fault latched", EventSeverity::Fault, message);
}

bool LoopCore::waitingForFrame(SteadyTime now) {
    if (frame_watchdog_.overdue(now)) {
        if (stalled_)
            return false;
        stalled_ = true;
        cameraStalled(now);
        return true;
    }
    // The newest command was computed from a frame that is still recent enough: it holds.
    // Re-sending it tells the driver the loop is alive (AmplifierDriver zeroes a command that
    // is not refreshed within its lifetime, so a dead loop cannot leave the field on).
    // (The simulated coils, without a watchdog, need no such sign.)
    if (armed_ && frame_watchdog_.enabled()) {
        if (Result<void> r = refreshCommand(); !r) {
            disarmBecause(FieldOffReason::CoilFault);
            commandFailed(r.error());
        }
    }
    return false;
}

// The newest command again: the waveform the device renders (not re-sent on the wire, only
// kept alive), or the static currents. A waveform the device has just turned out not to know
// falls back to the currents sampled at the last frame.
Result<void> LoopCore::refreshCommand() {
    if (device_waveform_) {
        Result<void> r = coils_.applyWaveform(*device_waveform_);
        if (r || coils_.rendersWaveforms())
            return r;
        waveform_unsupported_ = true;
        device_waveform_.reset();
        events_.coils("waveform", EventSeverity::Info, r.error().message);
    }
    return coils_.apply(telemetry_.currents_commanded_A);
}

void LoopCore::cameraStalled(SteadyTime now) {
    disarmBecause(FieldOffReason::CameraStalled);
    const auto silent =
        std::chrono::duration_cast<std::chrono::milliseconds>(frame_watchdog_.sinceLastFrame(now));
    setMessage("camera stalled: no new frame for " + std::to_string(silent.count()) +
               " ms (the frame watchdog allows " +
               std::to_string(frame_watchdog_.deadline().count()) +
               " ms): coils at zero; arm again once frames arrive");
    events_.source("frame watchdog", EventSeverity::Fault, message_);
    latchFault(FieldOffReason::CameraStalled, message_, 0);
}

void LoopCore::ensureDetections(const camera::Frame& frame) {
    if (detections_frame_ == frame.sequence)
        return;
    if (Result<void> r = detector_.detect(frame.image, detections_); !r) {
        detections_.clear();
        setMessage("detection failed: " + r.error().message);
    }
    detections_frame_ = frame.sequence;
}

void LoopCore::selectNearest(const camera::Frame& frame, PixelVec point_px, double radius_px) {
    trail_px_.clear();
    if (!detection_pass_done_) {
        // Nothing seen yet (the session's first frame): a full detection here would delay
        // this frame's coil command, so the click waits for this frame's observe().
        robot_tracker_.clear();
        pending_selection_ = PendingSelection{point_px, radius_px};
        return;
    }
    // The pass is at most tracking.full_detection_interval_s old; each track moves on by its
    // velocity to this frame's time, and the robot tracker's window does the rest.
    const double since_pass_s = frame.source_time_s - last_full_detection_s_;
    selection_candidates_.clear();
    for (const vision::Track& track : everything_tracker_.tracks()) {
        if (track.missed_frames > 0)
            continue;
        vision::Detection d = track.last;
        d.position_px = track.position_px + track.velocity_px_s * since_pass_s;
        selection_candidates_.push_back(d);
    }
    selectFrom(selection_candidates_, point_px, radius_px);
}

void LoopCore::selectFrom(std::span<const vision::Detection> candidates, PixelVec point_px,
                          double radius_px) {
    if (std::isinf(radius_px)) {
        if (candidates.empty()) {
            robot_tracker_.clear();
            setMessage("nothing to select: no robot detected in this frame");
            return;
        }
        robot_tracker_.selectNearest(point_px, candidates);
        return;
    }
    if (!robot_tracker_.select(point_px, candidates, radius_px))
        setMessage("");
}

void LoopCore::commandZero() {
    device_waveform_.reset();  // the zeros below (SET_CURRENTS) end it on the device
    telemetry_.currents_commanded_A = field_commander_.zero();
    telemetry_.field_commanded_mT = {};
    last_field_mT_ = {};
    if (armed_) {
        if (Result<void> r = coils_.apply(telemetry_.currents_commanded_A); !r)
            commandFailed(r.error());
    }
}

void LoopCore::commandFailed(const Error& error) {
    stopCoils();
    armed_ = false;
    disarmed_because_ = FieldOffReason::CoilFault;
    // A driver that has just faulted refuses the command as "not armed": its own message
    // names the cause (the amplifier's flags, its silence), so that one is kept.
    const coils::CoilStatus status = coils_.status();
    if (status.fault_flags != 0 || !status.connected) {
        setMessage("coil fault, coils stopped: " + status.message + " [flags " +
                   coils::describeFaultFlags(status.fault_flags) +
                   "]; fix the cause and arm again");
    } else {
        setMessage("coil command failed, coils stopped: " + error.message);
    }
    events_.coils("apply", EventSeverity::Fault, message_);
    latchFault(FieldOffReason::CoilFault, message_, status.fault_flags);
}

void LoopCore::checkCoilHealth(const coils::CoilStatus& coil_status) {
    const bool faulted = !coil_status.connected || coil_status.fault_flags != 0;
    if (armed_ && (faulted || !coil_status.armed)) {
        stopCoils();
        armed_ = false;
        disarmed_because_ = FieldOffReason::CoilFault;
        std::string why =
            coil_status.message.empty() ? std::string("amplifier not armed") : coil_status.message;
        if (coil_status.fault_flags != 0)
            why += " [flags " + coils::describeFaultFlags(coil_status.fault_flags) + "]";
        setMessage("coil fault, coils stopped: " + why + "; fix the cause and arm again");
        events_.coils("disarm", EventSeverity::Fault, message_);
        latchFault(FieldOffReason::CoilFault, message_, coil_status.fault_flags);
    } else if (!armed_ && faulted && !fault_) {
        // Disarmed, so nothing to stop; but the coils cannot be armed like this, and a run
        // that never armed must still learn that its amplifier went silent or faulted.
        std::string why = coil_status.message.empty() ? std::string("amplifier disconnected")
                                                      : coil_status.message;
        if (coil_status.fault_flags != 0)
            why += " [flags " + coils::describeFaultFlags(coil_status.fault_flags) + "]";
        setMessage("coil fault: " + why);
        latchFault(FieldOffReason::CoilFault, message_, coil_status.fault_flags);
    }
}

// steer() is read → update → write, as ros2_control's loop: read the robot and the coils,
// decide the field, command it; each step its own function below.
const TelemetrySample& LoopCore::steer(const camera::Frame& frame, SteadyTime available_at) {
    TelemetrySample& t = telemetry_;
    frame_watchdog_.frameArrived(available_at);
    stalled_ = false;
    seen_frame_ = true;
    t.frame_sequence = frame.sequence;
    t.t_s = frame.source_time_s;
    t.frame_time = frame.capture_time;

    watchArming();  // an Arm's answer, if it has come, counts from this frame on
    const vision::TrackUpdate update = readRobot(frame);
    readCoils();
    const FieldDecision decision = decideField(frame, update);
    writeField(frame, update, decision);

    const SteadyTime commanded_at = SteadyClock::now();
    t.loop_latency_ms = Milliseconds(commanded_at - available_at).count();
    latencies_.add(t.loop_latency_ms);
    session_timing_.add(frame.sequence, frame.source_time_s, commanded_at, t.loop_latency_ms);
    recordTruth(frame);
    return t;
}

// 1. Where is the robot?
vision::TrackUpdate LoopCore::readRobot(const camera::Frame& frame) {
    TelemetrySample& t = telemetry_;
    const vision::TrackUpdate update = robot_tracker_.update(frame.image, frame.source_time_s);
    t.track_state = toTrackState(update.status);
    t.robot_id = robot_tracker_.hasSelection() ? 0 : -1;
    const bool tracked = update.status == vision::TrackStatus::Tracking;
    if (update.status != vision::TrackStatus::NoSelection) {
        t.robot_px = update.position_px;
        t.robot_um = image_to_lab_.toLab(update.position_px);
        if (tracked) {
            if (trail_px_.size() == trail_capacity_)
                trail_px_.erase(trail_px_.begin());
            trail_px_.push_back(update.position_px);
        }
    }
    if (update.status == vision::TrackStatus::Lost) {
        setMessage(std::string("robot lost (") + vision::toString(update.reason) +
                   "): field off; click the robot to select it again");
    }
    return update;
}

// 2. Is the coil layer healthy?
void LoopCore::readCoils() {
    coils_.statusInto(coil_status_);
    telemetry_.currents_measured_A = coil_status_.measured_A;
    events_.coilStatus(coil_status_);
    checkCoilHealth(coil_status_);
}

// 3. Decide the field: calibrate-frame while it runs, else the controller (a robot to steer
// to a goal) or the field mode; then why it is off, when it is.
LoopCore::FieldDecision LoopCore::decideField(const camera::Frame& frame,
                                              const vision::TrackUpdate& update) {
    FieldDecision d;
    const bool tracked = update.status == vision::TrackStatus::Tracking;
    const bool have_robot = tracked || update.status == vision::TrackStatus::Coasting;
    d.field_mode = field_modes_.mode();
    const FieldMode field_mode = d.field_mode;
    // calibrate-frame (posted with its Arm) waits for the coils to confirm: its clock starts
    // at its first step.
    d.calibration = calibrating() && !arming_;
    if (d.calibration) {
        d.out = calibrationStep(frame.source_time_s, update);
        d.calibration = calibrating();
    }
    if (d.calibration) {
        // (the calibration's telemetry is filled in by calibrationStep)
    } else if (steersARobot(field_mode) && have_robot && has_goal_) {
        d.out = steerToGoal(frame.source_time_s, tracked);
    } else {
        TelemetrySample& t = telemetry_;
        t.phase = phaseName(control::ControlPhase::Idle);
        t.has_target = goal_um_.has_value();
        if (goal_um_)
            t.target_um = *goal_um_;
        if (tracked)
            t.velocity_um_s = image_to_lab_.displacementToLab(update.velocity_px_s);
    }
    d.desired_mT = d.out.field_mT;
    d.reason = whyTheFieldIsOff(update, d);
    d.rolling_to_goal = field_mode == FieldMode::ClosedLoopRolling && !d.calibration;
    if (d.reason == FieldOffReason::None && d.rolling_to_goal)
        d.desired_mT = field_modes_.rollAlong(d.out.field_mT, frame.source_time_s);
    if (d.calibration && d.reason != FieldOffReason::None &&
        d.reason != FieldOffReason::TrackCoasting) {
        endCalibration("the field went off (" + std::string(toString(d.reason)) + ")");
    }
    return d;
}

control::ControlOutput LoopCore::steerToGoal(double time_s, bool tracked) {
    TelemetrySample& t = telemetry_;
    control::ControlInput in;
    in.time_s = time_s;
    in.robot_position_um = t.robot_um;
    in.robot_valid = tracked;
    in.obstacles_um = obstacles_um_;
    in.obstacle_radius_um = settings_.control.robot_radius_um;
    // The field the robot really felt since the last frame (after the limits), so the
    // offset is learnt from it rather than from what was asked.
    in.applied_field_mT = last_field_mT_;
    const control::ControlOutput out = controller_.update(in);
    t.phase = phaseName(out.phase);
    t.offset_estimate_rad = out.offset_estimate_rad;
    t.offset_confidence = out.offset_confidence;
    t.heading_snr = out.heading_snr;
    t.window_n = out.window_n;
    t.velocity_um_s = out.velocity_um_s;
    t.node_index = out.node_index;
    t.node_count = out.node_count;
    t.has_target = true;
    t.target_um = out.aim_point_um;
    t.distance_to_goal_um = out.distance_to_goal_um;
    if (out.phase == control::ControlPhase::Done)
        goal_done_ = true;
    return out;
}

// The first reason that holds, in order of precedence; an open-loop mode's own field (and its
// reason) comes from openLoopField, which may replace the desired field.
FieldOffReason LoopCore::whyTheFieldIsOff(const vision::TrackUpdate& update, FieldDecision& d) {
    if (arming_)
        return FieldOffReason::Arming;  // zeros until the coils confirm (also on a second Arm)
    if (!armed_)
        return disarmed_because_;
    if (!steersARobot(d.field_mode) && !d.calibration)
        return openLoopField(telemetry_, d.desired_mT);
    if (update.status == vision::TrackStatus::NoSelection)
        return FieldOffReason::NoSelection;
    if (update.status == vision::TrackStatus::Lost)
        return FieldOffReason::TrackLost;
    if (!has_goal_ && !d.calibration)
        return FieldOffReason::NoGoal;
    if (goal_done_ && !d.calibration)
        return FieldOffReason::GoalDone;
    if (!d.out.field_on)
        return FieldOffReason::TrackCoasting;
    return FieldOffReason::None;
}

// 4. Command the coils. A rotating field the device renders itself goes as a waveform.
void LoopCore::writeField(const camera::Frame& frame, const vision::TrackUpdate& update,
                          const FieldDecision& d) {
    TelemetrySample& t = telemetry_;
    FieldOffReason reason = d.reason;
    if (reason == FieldOffReason::None) {
        const bool rotating = !d.calibration && (d.rolling_to_goal || !steersARobot(d.field_mode));
        reason = commandField(d.desired_mT, frame.source_time_s, rotating, d.rolling_to_goal);
    } else {
        commandZero();
        if (reason != FieldOffReason::ScriptEnded)
            field_modes_.stopped();  // (an ended script stays ended until the next Arm)
    }
    const bool tracked = update.status == vision::TrackStatus::Tracking;
    reason = watchHandedness(frame.source_time_s, tracked, reason);
    last_command_source_time_s_ = frame.source_time_s;
    t.armed = armed_;
    t.field_on = reason == FieldOffReason::None;
    t.field_off_reason = reason;
    const RotatingFieldWaveform* waveform = t.field_on ? field_modes_.rendered() : nullptr;
    t.rolling_alpha_rad = waveform ? waveform->alpha_rad : 0.0;
    t.rolling_frequency_Hz = waveform ? waveform->frequency_Hz : 0.0;
    t.field_rendering = !waveform ? "" : device_waveform_ ? "device" : "host";
}

// Ground truth rides along for telemetry only; the controller never saw it.
void LoopCore::recordTruth(const camera::Frame& frame) {
    TelemetrySample& t = telemetry_;
    t.has_truth = false;
    if (frame.ground_truth && !frame.ground_truth->particles.empty()) {
        const ParticleTruth& robot = frame.ground_truth->particles.front();
        t.has_truth = true;
        t.truth_robot_um = robot.position_um;
        t.truth_heading_rad = robot.heading_rad;
        t.truth_offset_rad = robot.moment_offset_rad;
    }
}

// The slew limit counts the source's time between commands, not the wall clock: in lockstep a
// simulated frame takes a millisecond of CPU but a frame period of world time.
FieldOffReason LoopCore::commandField(const FieldVector_mT& desired_mT, double t_s, bool rotating,
                                      bool rolling_to_goal) {
    TelemetrySample& t = telemetry_;
    std::optional<Result<coils::CommandedCurrents>> rendered =
        rotating ? commandDeviceWaveform() : std::nullopt;
    if (!rendered) {
        device_waveform_.reset();
        const double dt_s =
            last_command_source_time_s_ ? std::max(0.0, t_s - *last_command_source_time_s_) : 0.0;
        const auto dt = std::chrono::duration_cast<SteadyClock::duration>(Seconds(dt_s));
        const coils::CommandedCurrents c = field_commander_.command(desired_mT, dt);
        Result<void> r = coils_.apply(c.currents_A);
        rendered =
            r ? Result<coils::CommandedCurrents>(c) : Result<coils::CommandedCurrents>(r.error());
    }
    if (!rendered->ok()) {
        device_waveform_.reset();
        commandFailed(rendered->error());
        t.currents_commanded_A = {};
        t.field_commanded_mT = {};
        return FieldOffReason::CoilFault;
    }
    const coils::CommandedCurrents& c = rendered->value();
    t.currents_commanded_A = c.currents_A;
    t.field_commanded_mT = c.achieved_lab_mT;
    // Closed-loop rolling steers by the rolling heading: that is the "field" whose angle to
    // the velocity the controller learns as the offset.
    last_field_mT_ = rolling_to_goal
                         ? field_modes_.rollingHeadingVector(settings_.control.field_magnitude_mT)
                         : c.achieved_lab_mT;
    events_.commanded(c, t_s);
    return FieldOffReason::None;
}

// The rotating field being played, handed to the device to render (one SET_WAVEFORM per
// change instead of a staircase of one SET_CURRENTS a frame), limited so that every coil's
// peak stays within its limit. Nothing when no rotating field plays, or when the device
// renders none: then the caller samples the field. The first "unsupported" (the simulated
// coils, the lab's firmware, a protocol 1.0 amplifier, or one that answered NACK unknown
// type) is logged once and the loop samples from then on, for the session.
std::optional<Result<coils::CommandedCurrents>> LoopCore::commandDeviceWaveform() {
    const RotatingFieldWaveform* w = field_modes_.rendered();
    if (!w || waveform_unsupported_)
        return std::nullopt;
    const coils::CommandedWaveform cw =
        field_commander_.commandWaveform(*w, field_modes_.renderedPhase_rad());
    if (coils_.rendersWaveforms() && !coils_.canRender(cw.waveform)) {
        // This shape only (the lab firmware's equations): sample it, ask again next frame.
        if (!waveform_sampled_) {
            waveform_sampled_ = true;
            const Result<void> why = coils_.applyWaveform(cw.waveform);  // refused: the reason
            events_.coils("waveform", EventSeverity::Info,
                          why ? "the device cannot render this waveform: sampled on the host"
                              : why.error().message);
        }
        device_waveform_.reset();
        return std::nullopt;
    }
    if (waveform_sampled_) {
        waveform_sampled_ = false;
        events_.coils("waveform", EventSeverity::Info,
                      "the device renders the rotating field itself again");
    }
    if (Result<void> r = coils_.applyWaveform(cw.waveform); !r) {
        if (coils_.rendersWaveforms())
            return Result<coils::CommandedCurrents>(r.error());
        waveform_unsupported_ = true;
        device_waveform_.reset();
        events_.coils("waveform", EventSeverity::Info, r.error().message);
        return std::nullopt;
    }
    device_waveform_ = cw.waveform;
    return Result<coils::CommandedCurrents>(cw.now);
}

FieldOffReason LoopCore::openLoopField(TelemetrySample& t, FieldVector_mT& desired_mT) {
    const FieldModePlayer::OpenLoopField f = field_modes_.openLoop(t.t_s);
    t.phase = f.phase;
    desired_mT = f.field_mT;
    return f.off;
}

void LoopCore::observe(const camera::Frame& frame) {
    frame_rate_.add(frame.source_time_s);
    const bool due = frame.source_time_s - last_full_detection_s_ >=
                     settings_.tracking.full_detection_interval_s;
    if (!due && !pending_selection_ && detections_frame_ != frame.sequence)
        return;
    ensureDetections(frame);
    if (!detection_pass_done_)
        everything_tracker_.reserveFor(frame.image.cols, frame.image.rows, detections_.capacity());
    last_full_detection_s_ = frame.source_time_s;
    detection_pass_done_ = true;
    everything_tracker_.update(detections_, frame.source_time_s);
    if (pending_selection_) {
        selectFrom(detections_, pending_selection_->point_px, pending_selection_->radius_px);
        pending_selection_.reset();
    }

    // Everything but the robot itself is an obstacle for the planner.
    obstacles_um_.clear();
    const double self_radius_px = image_to_lab_.toPixels(settings_.control.robot_radius_um * 1.5);
    const bool has_robot = robot_tracker_.hasSelection();
    const PixelVec robot_px = robot_tracker_.position_px();
    for (const vision::Detection& d : detections_) {
        if (has_robot && (d.position_px - robot_px).norm() < self_radius_px)
            continue;
        obstacles_um_.push_back(image_to_lab_.toLab(d.position_px));
    }
}

void LoopCore::fillSnapshot(LoopSnapshot& s) const {
    s.telemetry = telemetry_;
    s.image_to_lab = image_to_lab_;
    // A pooled snapshot's vectors keep their capacity; give them the loop's own once, so that
    // a trail or a crowd that grows a little each frame does not reallocate each frame.
    s.particles.reserve(obstacles_um_.capacity());
    s.obstacles_um.reserve(obstacles_um_.capacity());
    s.trail_px.reserve(trail_capacity_);
    s.particles.clear();
    for (const vision::Track& track : everything_tracker_.tracks()) {
        if (track.missed_frames > 0)
            continue;
        s.particles.push_back(ParticleRecord{
            telemetry_.frame_sequence, track.id, track.position_px.x, track.position_px.y,
            track.last.mass, track.last.size_px, track.last.eccentricity});
    }
    s.trail_px.assign(trail_px_.begin(), trail_px_.end());
    s.search_region_px.reset();
    if (robot_tracker_.hasSelection()) {
        const cv::Rect roi = robot_tracker_.lastRoi_px();
        if (roi.area() > 0)
            s.search_region_px = PixelRect{PixelVec{roi.x - 0.5, roi.y - 0.5},
                                           PixelVec{double(roi.width), double(roi.height)}};
    }
    const auto nodes = controller_.pathNodes();
    s.path_nodes_um.assign(nodes.begin(), nodes.end());
    const auto planned = controller_.plannedPath();
    s.planned_path_um.assign(planned.begin(), planned.end());
    s.goal_um = goal_um_;
    s.obstacles_um.assign(obstacles_um_.begin(), obstacles_um_.end());
    s.obstacle_radius_um = settings_.control.robot_radius_um + settings_.control.obstacle_margin_um;
    coils_.statusInto(s.coils);
    s.statistics.latency_ms_median = latencies_.quantile(0.5);
    s.statistics.latency_ms_p99 = latencies_.quantile(0.99);
    s.statistics.session = session_timing_.figures();
    s.statistics.fps = frame_rate_.fps();
    s.message = message_;
    s.fault = fault_;
    s.frame_calibration = calibration_status_;
}

}  // namespace microsteer::pipeline
