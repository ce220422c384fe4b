#pragma once
// The LoopPort of the real application: owns a pipeline::ClosedLoop on devices opened from the
// session's settings, and reopens them when the user picks another source or coil backend.
//
// Devices open and close on the port's own worker thread (one request after another: a device
// is never opened twice at once), so the GUI thread never waits for a camera that takes seconds
// to answer. The GUI thread only swaps shared pointers under a short lock.

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "LoopPort.h"
#include "RecordingTap.h"
#include "microsteer/pipeline/ClosedLoop.h"

namespace microsteer::sim {
class World;
}

namespace microsteer::ui {

// Opens the devices a restart asks for (pipeline::openDevices in the app; tests pass a slow or
// failing one). Runs on the port's worker thread; calls the observer before each device.
using DeviceOpener = std::function<Result<pipeline::Devices>(const pipeline::PipelineSettings&,
                                                             const pipeline::DeviceOpenObserver&)>;

class ClosedLoopPort : public LoopPort {
  public:
    // A port with no loop yet, holding the settings; restart() opens and starts.
    static std::unique_ptr<ClosedLoopPort> stopped(const pipeline::PipelineSettings& settings,
                                                   DeviceOpener opener = {});
    // Starts the loop on devices the caller opened (a test wrapping the coil driver).
    static std::unique_ptr<ClosedLoopPort> start(pipeline::Devices devices,
                                                 const pipeline::PipelineSettings& settings);
    ~ClosedLoopPort() override;
    ClosedLoopPort(const ClosedLoopPort&) = delete;
    ClosedLoopPort& operator=(const ClosedLoopPort&) = delete;

    std::shared_ptr<const pipeline::LoopSnapshot> latestSnapshot() const override;
    PortState state() const override;
    void selectRobotAt(PixelVec point_px, double radius_px) override;
    void clearSelection() override;
    void setTarget(LabVec_um target_um) override;
    void setPath(std::vector<LabVec_um> path_um) override;
    void clearGoal() override;
    void arm() override;
    void disarm() override;
    void emergencyStop() noexcept override;
    void restart(const pipeline::PipelineSettings& settings) override;
    void requestStop() override;
    void cancelRestart() override;
    void stop() override;
    pipeline::PipelineSettings settings() const override;
    void applyControllerSettings(const control::ControllerSettings& settings) override;
    void applyFieldMode(const pipeline::FieldModeSettings& settings,
                        std::shared_ptr<const pipeline::FieldScript> script) override;
    void applyTrackingSettings(const pipeline::TrackingSettings& settings) override;
    bool resetSimulatedRobot() override;
    void calibrateFrame(const pipeline::FrameCalibrationSettings& settings) override;
    void applyCameraToCoilFrame(double rotation_deg, bool mirror) override;
    std::string startupReport() const override;
    RecordingTap* recordingTap() override { return tap_.get(); }
    std::shared_ptr<DeviceEventLog> eventLog() const override { return events_; }

    // Blocks until the worker has nothing left to do (tests; the app never waits).
    void waitUntilIdle();
    // For tests and the recorder: the loop itself (nullptr before the first start).
    pipeline::ClosedLoop* loop();

  private:
    struct Job {
        enum class Kind { Restart, Stop } kind{Kind::Restart};
        pipeline::PipelineSettings settings;
        std::uint64_t id{0};
    };

    explicit ClosedLoopPort(DeviceOpener opener);
    std::shared_ptr<pipeline::ClosedLoop> current() const;
    void post(pipeline::LoopCommand command);
    void postTo(pipeline::ClosedLoop& loop, pipeline::LoopCommand command);
    void enqueue(Job job);
    void work(std::stop_token stop);
    void runRestart(const Job& job);
    // Takes the running loop out of the port, stops it (coils to zero) and closes its devices,
    // keeping its last snapshot. On the worker (or, at shutdown, on the caller).
    void stopAndClose();
    bool cancelled(std::uint64_t job_id) const;  // under mutex_
    void setBusy(std::optional<DeviceStep> step);
    void changed();  // under mutex_: one more revision
    std::shared_ptr<pipeline::ClosedLoop> makeLoop(pipeline::Devices devices,
                                                   const pipeline::PipelineSettings& settings);

    // The session's one event log: every opening (by the default opener), and every loop's
    // events (a custom opener's log is copied in when its loop starts).
    const std::shared_ptr<DeviceEventLog> events_{std::make_shared<DeviceEventLog>()};
    const DeviceOpener opener_;
    // Shared with the loop's observer, which may outlive a restart by a frame.
    std::shared_ptr<RecordingTap> tap_{std::make_shared<RecordingTap>()};

    mutable std::mutex mutex_;  // everything below; never held while a device is called
    std::condition_variable work_changed_;
    std::deque<Job> jobs_;
    bool working_{false};
    std::uint64_t next_job_id_{1};
    // Requests with an id below this were cancelled.
    std::uint64_t cancelled_below_{0};
    std::shared_ptr<pipeline::ClosedLoop> loop_;
    std::shared_ptr<sim::World> world_;
    // The last snapshot of a loop that was stopped, so the view keeps its last frame.
    std::shared_ptr<const pipeline::LoopSnapshot> last_snapshot_;
    pipeline::PipelineSettings settings_;
    // The script scripted mode plays; posted again to every loop a restart starts.
    std::shared_ptr<const pipeline::FieldScript> field_script_;
    // What the last start did with the tracking settings (StartupTracking).
    std::string startup_report_;
    PortState state_;

    std::jthread worker_;  // last: it stops (and is joined) before the members it uses go
};

}  // namespace microsteer::ui
