#pragma once
// The per-frame work of the loop, on one thread: apply the commands, track the selected
// robot, control, command the coils (the critical path: steer()); then detect and link
// everything in view, refresh the obstacles and fill a snapshot (observe(), off the critical
// path). ClosedLoop runs it on its loop thread; the lockstep runner (CLI, trials, tests) runs
// it on the caller's thread, deterministically.

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "microsteer/camera/Frame.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/FieldCommander.h"
#include "microsteer/control/HandednessCheck.h"
#include "microsteer/control/SteeringController.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/core/Telemetry.h"
#include "microsteer/pipeline/FieldModePlayer.h"
#include "microsteer/pipeline/FrameCalibration.h"
#include "microsteer/pipeline/FrameRateMeter.h"
#include "microsteer/pipeline/FrameWatchdog.h"
#include "microsteer/pipeline/LatencyWindow.h"
#include "microsteer/pipeline/LoopCommand.h"
#include "microsteer/pipeline/LoopEvents.h"
#include "microsteer/pipeline/LoopFault.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/PipelineSettings.h"
#include "microsteer/pipeline/SessionTiming.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/MultiObjectTracker.h"
#include "microsteer/vision/RobotTracker.h"

namespace microsteer::pipeline {

class LoopCore {
  public:
    // `frame_watchdog`: frameWatchdogFor(devices) for a loop on real devices.
    LoopCore(coils::CoilDriver& coils, coils::FieldCommander field_commander,
             ImageToLab image_to_lab, const PipelineSettings& settings,
             FrameWatchdog frame_watchdog);

    void handle(const LoopCommand& command, const camera::Frame& current_frame);
    // Zero and disarm at once. The next steer() keeps the field off until an Arm command.
    void emergencyStop() noexcept;
    // The loop has ended: zero and disarm, and let the telemetry say so.
    void shutdown() noexcept;
    // Something on the loop thread threw: zero the coils first, then latch the fault.
    void loopFailed(std::string_view what) noexcept;

    // The runner starts waiting for frames now (the loop thread starts, a lockstep step
    // begins): the frame watchdog counts from here until the next frame.
    void restartFrameWatchdog(SteadyTime now) { frame_watchdog_.restart(now); }
    // Called by the runner while it waits and no frame has come. Past the frame watchdog's
    // deadline: coils to zero, fault "camera stalled" (true once per stall, so the runner
    // can publish it). Within it: the last command still holds, and the coils are told the
    // loop is alive (a driver zeroes a command that is not refreshed).
    bool waitingForFrame(SteadyTime now);

    // The critical path. `available_at` is when the frame reached the loop; the latency is
    // measured from there to the coil command.
    const TelemetrySample& steer(const camera::Frame& frame, SteadyTime available_at);

    // Off the critical path: full detection (at the configured interval), linking, obstacles.
    void observe(const camera::Frame& frame);

    // Where the loop logs its devices' events (the runners set it from Devices::events).
    void setEvents(LoopEvents events) { events_ = std::move(events); }
    LoopEvents& events() { return events_; }

    void fillSnapshot(LoopSnapshot& out) const;
    const TelemetrySample& telemetry() const { return telemetry_; }
    const LatencyWindow& latencies() const { return latencies_; }
    const SessionTiming& sessionTiming() const { return session_timing_; }
    std::span<const vision::Detection> detections() const { return detections_; }
    const std::string& message() const { return message_; }
    bool armed() const { return armed_; }
    // An Arm was requested and the coils have not answered yet: the field stays off.
    bool arming() const { return arming_; }
    // Looks at the coils' answer to the pending Arm (steer() does it first thing each frame);
    // armed, or the failure reported, once they have answered.
    void watchArming();
    // Gives up on a pending Arm that the coils do not answer: coils stopped, `why` reported
    // as a failure to arm (the lockstep runner's bound on its wait).
    void abandonArming(std::string_view why);
    // The fault that keeps the field off until the next Arm; unset when there is none.
    const std::optional<LoopFault>& fault() const { return fault_; }
    const FrameWatchdog& frameWatchdog() const { return frame_watchdog_; }
    // The latest calibrate-frame (running or finished); unset before the first.
    const std::optional<FrameCalibrationStatus>& frameCalibration() const {
        return calibration_status_;
    }

  private:
    // steer()'s steps (read → update → write).
    struct FieldDecision {
        control::ControlOutput out{};
        FieldVector_mT desired_mT{};
        FieldOffReason reason{FieldOffReason::None};
        FieldMode field_mode{FieldMode::ClosedLoop};  // as it was when the frame came
        bool calibration{false};      // calibrate-frame decides the field this frame
        bool rolling_to_goal{false};  // closed-loop rolling: the field rolls along out.field_mT
    };
    vision::TrackUpdate readRobot(const camera::Frame& frame);
    void readCoils();
    FieldDecision decideField(const camera::Frame& frame, const vision::TrackUpdate& update);
    control::ControlOutput steerToGoal(double time_s, bool tracked);
    FieldOffReason whyTheFieldIsOff(const vision::TrackUpdate& update, FieldDecision& d);
    void writeField(const camera::Frame& frame, const vision::TrackUpdate& update,
                    const FieldDecision& d);
    void recordTruth(const camera::Frame& frame);

    // A click: selected from the last detection pass's tracks, or after this frame's
    // observe() when there was no pass yet (no full-frame detection on the critical path).
    void selectNearest(const camera::Frame& frame, PixelVec point_px, double radius_px);
    void selectFrom(std::span<const vision::Detection> candidates, PixelVec point_px,
                    double radius_px);
    void ensureDetections(const camera::Frame& frame);
    void requestArming();
    void becomeArmed();
    void armingFailed(const std::string& why);
    // The coils to zero and disarmed; a pending arm request is cancelled with them.
    void stopCoils() noexcept;
    void commandZero();
    // Step 4 of steer(): the field on the coils (a waveform the device renders when
    // `rotating` and it can, else the sampled field); returns None or CoilFault.
    FieldOffReason commandField(const FieldVector_mT& desired_mT, double t_s, bool rotating,
                                bool rolling_to_goal);
    std::optional<Result<coils::CommandedCurrents>> commandDeviceWaveform();
    Result<void> refreshCommand();  // the heartbeat's re-send of the newest command
    // Coils already stopped: remember why, for the snapshot and the CLI's exit status.
    void latchFault(FieldOffReason reason, const std::string& message, std::uint32_t flags);
    void disarmBecause(FieldOffReason reason) noexcept;
    void checkCoilHealth(const coils::CoilStatus& status);
    // apply() refused: coils stopped, the driver's own cause kept when it has one.
    void commandFailed(const Error& error);
    void cameraStalled(SteadyTime now);
    // Rebuilds the detector and the robot tracker; keeps the selection where it is.
    void applyTrackingSettings(const TrackingSettings& tracking);
    // A target or path checked against the frame's field of view (control/GoalCheck.h); a
    // refused one clears the goal and says why in the message.
    void setGoal(control::Goal goal, const camera::Frame& current_frame);
    void setMessage(std::string text) { message_ = std::move(text); }
    // calibrate-frame (LoopCore.cpp's FrameCalibration block).
    bool calibrating() const { return calibration_ && !calibration_->finished(); }
    void startCalibration(const FrameCalibrationSettings& settings);
    control::ControlOutput calibrationStep(double time_s, const vision::TrackUpdate& update);
    void endCalibration(const std::string& failure);
    void setCameraToCoilFrame(const SetCameraToCoilFrame& frame);
    // The live handedness check after the coils were commanded; returns the reason the field
    // is off now (WrongHandedness when it tripped: coils stopped, fault latched).
    FieldOffReason watchHandedness(double time_s, bool tracked, FieldOffReason reason);
    // Step 3 of steer() for the modes without a robot to steer (manual, rolling, scripted):
    // the field they apply, and why it is off when it is.
    FieldOffReason openLoopField(TelemetrySample& t, FieldVector_mT& desired_mT);

    coils::CoilDriver& coils_;
    coils::FieldCommander field_commander_;
    ImageToLab image_to_lab_;
    PipelineSettings settings_;

    vision::BlobDetector detector_;
    vision::RobotTracker robot_tracker_;
    vision::MultiObjectTracker everything_tracker_;
    control::SteeringController controller_;
    FieldModePlayer field_modes_;

    std::vector<vision::Detection> detections_;
    std::uint64_t detections_frame_{~0ULL};
    double last_full_detection_s_{-1e300};
    bool detection_pass_done_{false};
    // The last pass's tracks moved on to the clicked frame's time (reserved: no allocation).
    std::vector<vision::Detection> selection_candidates_;
    struct PendingSelection {
        PixelVec point_px;
        double radius_px;
    };
    std::optional<PendingSelection> pending_selection_;
    coils::CoilStatus coil_status_;  // this frame's, read in place (no allocation)
    std::vector<LabVec_um> obstacles_um_;
    std::vector<PixelVec> trail_px_;
    std::size_t trail_capacity_{0};

    bool armed_{false};
    bool arming_{false};  // an arm request is out and unanswered
    // Why the coils are disarmed; shown until the next explicit Arm.
    FieldOffReason disarmed_because_{FieldOffReason::NotArmed};
    bool has_goal_{false};
    bool goal_done_{false};
    std::optional<LabVec_um> goal_um_;
    control::Goal goal_;  // the current goal, set again after a new selection
    std::optional<double> last_command_source_time_s_;
    FieldVector_mT last_field_mT_{};
    // The waveform the device renders now (the loop's newest command), if any.
    std::optional<CoilWaveform_A> device_waveform_;
    bool waveform_unsupported_{false};  // the device said it renders none: sample, this session
    // The device renders some waveforms but not the one playing now (canRender false): it is
    // sampled, and the reason was logged once, until a waveform it can render comes.
    bool waveform_sampled_{false};
    TelemetrySample telemetry_{};
    LatencyWindow latencies_;
    SessionTiming session_timing_;
    // Processed frames per second from the frames' own timestamps (the HUD's fps).
    FrameRateMeter frame_rate_;
    std::string message_;
    FrameWatchdog frame_watchdog_;
    bool stalled_{false};  // the watchdog has fired and no frame has come since
    bool seen_frame_{false};
    std::optional<LoopFault> fault_;
    LoopEvents events_;
    control::HandednessCheck handedness_;
    std::optional<FrameCalibration> calibration_;
    std::optional<FrameCalibrationStatus> calibration_status_;
};

}  // namespace microsteer::pipeline
