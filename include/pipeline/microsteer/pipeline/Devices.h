#pragma once
// The devices a loop runs on, chosen by configuration: "sim" (the default: one simulated
// world shared by the simulated microscope and the simulated coils), or real ones.

#include <functional>
#include <memory>
#include <string>

#include "microsteer/camera/FrameSource.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/core/DeviceEventLog.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/core/Result.h"
#include "microsteer/pipeline/FrameWatchdog.h"
#include "microsteer/pipeline/LoopEvents.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::sim {
class World;
}

namespace microsteer::pipeline {

struct Devices {
    std::unique_ptr<camera::FrameSource> camera;
    std::unique_ptr<coils::CoilDriver> coils;
    // Set when the simulated world is in use (for ground truth and the Source panel).
    std::shared_ptr<sim::World> world;
    // How the camera's pixels map to the lab frame.
    ImageToLab image_to_lab{1.0, 1};
    // Frames arrive at the source's own rate (a live camera, the simulator in real time), so the
    // loop's threads sleep between frames and may run at real-time priority. A file, an image
    // sequence or the free-running simulator deliver as fast as they are read: real-time
    // threads would then hold both cores and starve the GUI.
    bool source_sets_the_pace{false};
    // The simulated world's coils: their field acts only when the simulator renders a frame,
    // so a late frame cannot leave it on (no frame watchdog). False for anything real,
    // including an amplifier whose currents are mirrored into the simulated world.
    bool coils_simulated{false};
    // A real source's first frame (already grabbed to learn the image size; the loop still
    // receives it): what the detector settings of a new source are estimated from.
    camera::FramePtr first_frame;
    // The session's device event log: openDevices logged the opening there, the loop logs
    // arm, disarm, faults, stalls and stops there. Shared with whoever shows it (the window,
    // the CLI's --verbose, a recording).
    std::shared_ptr<DeviceEventLog> events;
};

// Which device openDevices is busy with: for a progress line ("opening the source …"), and so
// that a caller can name the device that failed (the error is the last role announced).
enum class DeviceRole { SimulatedWorld = 1, Source, Coils };
const char* toString(DeviceRole role);  // "simulated world" | "source" | "coils"
// Called on the opening thread just before each device opens.
using DeviceOpenObserver = std::function<void(DeviceRole role)>;

// A device's label in the event log: "source: sim", "coils: tty:/dev/pts/3", "simulated world".
std::string deviceLabel(DeviceRole role, const PipelineSettings& settings);

// Opens the camera and the coils the settings name. Errors name the device and what to do.
// Each opening and its outcome (a failure too) goes into `events` (a new log when null),
// which the returned Devices::events holds.
Result<Devices> openDevices(const PipelineSettings& settings);
Result<Devices> openDevices(const PipelineSettings& settings, const DeviceOpenObserver& observer,
                            std::shared_ptr<DeviceEventLog> events = nullptr);

// What a loop on these devices logs its events through, under their labels; gives `devices` a
// new log when it has none (devices a test put together by hand).
LoopEvents loopEventsFor(Devices& devices, const PipelineSettings& settings);

// The frame watchdog a loop on these devices runs: the source's nominal rate, off for the
// simulated coils (see FrameWatchdog.h).
FrameWatchdog frameWatchdogFor(const Devices& devices);

// What openDevices() puts in Devices::source_sets_the_pace for these settings: a live camera,
// the simulator in real time, or a recording played at its frame rate. The recorder asks it
// too: a free-running source can wait for the disk, a paced one must not.
bool sourceSetsThePace(const PipelineSettings& settings);

}  // namespace microsteer::pipeline
