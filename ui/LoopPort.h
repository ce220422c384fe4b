#pragma once
// What the window needs from a running loop: observe the newest snapshot, send commands, change
// devices, stop. The real implementation forwards to pipeline::ClosedLoop (ClosedLoopPort); GUI
// tests that need no physics use a fake. Every call returns at once: the GUI never waits for the
// loop, and never for a device (opening and closing happen on the port's own worker thread; the
// window polls state() to show what is under way). Only stop(), at shutdown, waits.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "PortState.h"
#include "microsteer/core/DeviceEventLog.h"
#include "microsteer/core/Result.h"
#include "microsteer/core/Vec2.h"
#include "microsteer/pipeline/FieldScript.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::ui {

class RecordingTap;

class LoopPort {
  public:
    virtual ~LoopPort() = default;

    // The running loop's newest snapshot, else the last one of the loop that ran before
    // (so the view keeps its last frame); nullptr when no loop ever produced one.
    virtual std::shared_ptr<const pipeline::LoopSnapshot> latestSnapshot() const = 0;
    // Whether a loop runs, what the worker is busy with, and why the last start failed.
    virtual PortState state() const = 0;

    virtual void selectRobotAt(PixelVec point_px, double radius_px) = 0;
    virtual void clearSelection() = 0;
    virtual void setTarget(LabVec_um target_um) = 0;
    // The path as drawn; the controller resamples it to its node spacing.
    virtual void setPath(std::vector<LabVec_um> path_um) = 0;
    virtual void clearGoal() = 0;
    virtual void arm() = 0;
    virtual void disarm() = 0;
    // Coils to zero and disarm from the calling thread, at once.
    virtual void emergencyStop() noexcept = 0;

    // New devices (another source or coil backend): returns at once; the worker stops the
    // running loop (coils to zero), opens the new devices and starts again. state() shows the
    // step under way and, afterwards, whether it runs or which device failed and why.
    virtual void restart(const pipeline::PipelineSettings& settings) = 0;
    // Ends the running loop (coils to zero, devices closed) on the worker; returns at once.
    virtual void requestStop() = 0;
    // Abandons the restart under way: the window is free at once; a device still opening is
    // closed by the worker when it answers, and nothing starts on it.
    virtual void cancelRestart() = 0;
    // Shutdown: ends the loop, zeroes the coils, joins its threads; waits for a device still
    // opening. Idempotent. Only for the end of the session (the window is gone by then).
    virtual void stop() = 0;

    // The session's settings as they are now (what Session > Export writes): those of the
    // latest restart, even when it failed.
    virtual pipeline::PipelineSettings settings() const = 0;
    // Live changes the loop applies at its next frame.
    virtual void applyControllerSettings(const control::ControllerSettings& settings) = 0;
    // The field mode and its parameters, and in scripted mode the script (already read).
    virtual void applyFieldMode(const pipeline::FieldModeSettings& settings,
                                std::shared_ptr<const pipeline::FieldScript> script) = 0;
    // The detector and the selected robot's search region (the Tracking panel).
    virtual void applyTrackingSettings(const pipeline::TrackingSettings& settings) = 0;
    // With the simulated world: puts the robot back in the middle of the view (nothing when the
    // world is not simulated). Returns false when there is no simulated world to reset.
    virtual bool resetSimulatedRobot() { return false; }
    // calibrate-frame with the selected robot: arms the coils and starts it (its progress and
    // result come in the snapshots' frame_calibration).
    virtual void calibrateFrame(const pipeline::FrameCalibrationSettings& settings) {
        (void)settings;
    }
    // A new camera-to-coil frame for the session's settings and the running loop.
    virtual void applyCameraToCoilFrame(double rotation_deg, bool mirror) {
        (void)rotation_deg;
        (void)mirror;
    }
    // What the last start did with the tracking settings (e.g. estimated them from the new
    // source's first frame); empty when it kept them.
    virtual std::string startupReport() const { return {}; }
    // Where the record button plugs its recorder in; nullptr = this loop cannot record.
    virtual RecordingTap* recordingTap() { return nullptr; }
    // The session's device event log (View > Event log, and every recording's events CSV):
    // the same log for the whole session, across restarts; nullptr = this port keeps none.
    virtual std::shared_ptr<DeviceEventLog> eventLog() const { return nullptr; }
};

}  // namespace microsteer::ui
