#include "microsteer/pipeline/Devices.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "PacedFrameSource.h"
#include "PrimedFrameSource.h"
#include "WorldMirroringCoils.h"
#include "microsteer/camera/OpenCameraSource.h"
#include "microsteer/coils/CalibrationFullScale.h"
#include "microsteer/coils/OpenAmplifier.h"
#include "microsteer/pipeline/SettingsRanges.h"
#include "microsteer/record/ReplaySource.h"
#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::pipeline {

namespace {

// A real camera may need a moment to deliver its first frame (auto-exposure, negotiation).
constexpr std::chrono::milliseconds kFirstFrameTimeout{5000};

bool isSimulated(const std::string& spec) {
    return spec == "sim";
}

constexpr std::string_view kReplayScheme = "replay:";

// A camera, a file, an image sequence, or the replay of a raw recording.
Result<std::unique_ptr<camera::FrameSource>> openSource(const PipelineSettings& settings) {
    const std::string& spec = settings.source.spec;
    if (spec.rfind(kReplayScheme, 0) == 0) {
        // As fast as it is read; played at its frame rate by PacedFrameSource like any recorded
        // material (openDevices), when the source setting says so.
        Result<std::unique_ptr<record::ReplaySource>> replay =
            record::ReplaySource::open(spec.substr(kReplayScheme.size()));
        if (!replay)
            return replay.error();
        return std::unique_ptr<camera::FrameSource>(std::move(replay.value()));
    }
    camera::CameraSourceOptions options;
    if (settings.source.fps > 0.0)
        options.image_sequence_fps = settings.source.fps;
    options.genicam = settings.source.genicam;
    return camera::openCameraSource(spec, options);
}

Result<Devices> openRealCamera(const PipelineSettings& settings, Devices devices) {
    Result<std::unique_ptr<camera::FrameSource>> opened = openSource(settings);
    if (!opened)
        return opened.error();
    // The loop needs the image height to place the lab origin: look at the first frame.
    Result<camera::FramePtr> first = opened.value()->grab(kFirstFrameTimeout);
    if (!first) {
        return makeError(first.error().category,
                         opened.value()->describe() + ": no first frame: " + first.error().message);
    }
    devices.image_to_lab = ImageToLab(settings.source.um_per_px, first.value()->image.rows);
    devices.first_frame = first.value();
    devices.camera =
        std::make_unique<PrimedFrameSource>(std::move(opened.value()), std::move(first.value()));
    return devices;
}

bool isLiveCamera(const std::string& spec) {
    return spec.starts_with("opencv:") || spec.starts_with("genicam:");
}

}  // namespace

const char* toString(DeviceRole role) {
    switch (role) {
        case DeviceRole::SimulatedWorld:
            return "simulated world";
        case DeviceRole::Source:
            return "source";
        case DeviceRole::Coils:
            return "coils";
    }
    return "device";
}

FrameWatchdog frameWatchdogFor(const Devices& devices) {
    if (devices.coils_simulated || !devices.camera)
        return FrameWatchdog::disabled();
    return FrameWatchdog::forSource(devices.camera->nominalFps());
}

bool sourceSetsThePace(const PipelineSettings& settings) {
    if (isSimulated(settings.source.spec))
        return settings.simulation.realtime;
    return isLiveCamera(settings.source.spec) || settings.source.play_at_frame_rate;
}

std::string deviceLabel(DeviceRole role, const PipelineSettings& settings) {
    switch (role) {
        case DeviceRole::SimulatedWorld:
            return "simulated world";
        case DeviceRole::Source:
            return "source: " + settings.source.spec;
        case DeviceRole::Coils:
            return "coils: " + settings.coils.spec;
    }
    return "device";
}

LoopEvents loopEventsFor(Devices& devices, const PipelineSettings& settings) {
    if (!devices.events)
        devices.events = std::make_shared<DeviceEventLog>();
    return LoopEvents(devices.events, deviceLabel(DeviceRole::Coils, settings),
                      deviceLabel(DeviceRole::Source, settings));
}

Result<Devices> openDevices(const PipelineSettings& settings) {
    return openDevices(settings, {});
}

namespace {

// The amplifier the settings name, connected (openAmplifier returns connected drivers).
Result<std::unique_ptr<coils::CoilDriver>> openRealCoils(const PipelineSettings& settings) {
    Result<coils::AmplifierSpec> spec =
        coils::AmplifierSpec::fromStrings(settings.coils.spec, settings.coils.protocol,
                                          static_cast<std::uint32_t>(settings.coils.baud));
    if (!spec)
        return spec.error();
    // The driver checks every command against the configured limit too (narrowed by the
    // amplifier's HELLO); the loop's limiter gets the same effective limit from it.
    spec.value().options.max_current_A = settings.coils.limits.max_abs_A;
    // SerialTransfer firmware takes duty cycles: the calibration's full scale, else the
    // setting's.
    spec.value().options.full_scale_A = settings.coils.full_scale_A;
    if (!settings.coils.calibration_file.empty()) {
        auto fs = coils::fullScaleFromCalibrationFile(settings.coils.calibration_file);
        if (!fs)
            return fs.error();
        if (*fs)
            spec.value().options.full_scale_A = **fs;
    }
    // The amplifier's I/O thread puts emergency stops on the wire: one above the loop.
    spec.value().options.io_thread_priority =
        settings.loop.realtime_priority ? settings.loop.loop_priority + 1 : 0;
    return coils::openAmplifier(spec.value());
}

// Logs a device's opening: what it is, or why it did not open (the error keeps its text).
template <class T>
Result<T> logged(Result<T> opened, DeviceEventLog& events, DeviceRole role,
                 const PipelineSettings& settings, std::string_view operation) {
    const std::string label = deviceLabel(role, settings);
    if (!opened) {
        events.append(label, std::string(operation) + " failed", EventSeverity::Fault,
                      opened.error().message);
    }
    return opened;
}

}  // namespace

Result<Devices> openDevices(const PipelineSettings& settings, const DeviceOpenObserver& observer,
                            std::shared_ptr<DeviceEventLog> events) {
    if (!events)
        events = std::make_shared<DeviceEventLog>();
    const auto announce = [&](DeviceRole role) {
        if (observer)
            observer(role);
    };
    announce(DeviceRole::Source);
    // Settings from anywhere (a file, the CLI, the GUI's panels) meet their ranges here before
    // any device opens: an absurd value would otherwise hang the simulator or the detector.
    if (Result<void> valid = validateSettings(settings); !valid) {
        events->append("settings", "check", EventSeverity::Fault, valid.error().message);
        return valid.error();
    }
    Devices devices;
    devices.events = events;
    std::unique_ptr<coils::CoilDriver> simulated_coils;
    const bool sim_camera = isSimulated(settings.source.spec);
    const bool sim_coils = isSimulated(settings.coils.spec);
    if (sim_camera || sim_coils) {
        announce(DeviceRole::SimulatedWorld);
        // One world for the simulated microscope and the simulated coils, so the coils move
        // what the camera sees.
        try {
            sim::SimulatedRig rig = sim::makeSimulatedRig(settings.simulation);
            devices.world = rig.world;
            if (sim_camera) {
                devices.image_to_lab = settings.simulation.imageToLab();
                devices.source_sets_the_pace = sourceSetsThePace(settings);
                devices.camera = std::move(rig.camera);
            }
            simulated_coils = std::move(rig.coils);
        } catch (const std::exception& e) {
            const std::string text = std::string("simulation settings: ") + e.what();
            events->append("simulated world", "create failed", EventSeverity::Fault, text);
            return makeError(ErrorCategory::InvalidArgument, text);
        }
    }
    if (!sim_camera) {
        announce(DeviceRole::Source);
        Result<Devices> with_camera = logged(openRealCamera(settings, std::move(devices)), *events,
                                             DeviceRole::Source, settings, "open");
        if (!with_camera)
            return with_camera.error();
        devices = std::move(with_camera.value());
        // Paced once, here, when source.play_at_frame_rate says so (never by
        // simulation.realtime, which is the simulated microscope's).
        devices.camera = pacedIfPlayedAtFrameRate(settings, std::move(devices.camera));
        devices.source_sets_the_pace = sourceSetsThePace(settings);
    }
    events->append(deviceLabel(DeviceRole::Source, settings), "open", EventSeverity::Info,
                   devices.camera->describe());
    if (sim_coils) {
        devices.coils = std::move(simulated_coils);
        devices.coils_simulated = true;
    } else {
        announce(DeviceRole::Coils);
        Result<std::unique_ptr<coils::CoilDriver>> amplifier =
            logged(openRealCoils(settings), *events, DeviceRole::Coils, settings, "connect");
        if (!amplifier)
            return amplifier.error();
        if (devices.world) {
            devices.coils =
                std::make_unique<WorldMirroringCoils>(std::move(amplifier.value()), devices.world);
        } else {
            devices.coils = std::move(amplifier.value());
        }
    }
    events->append(deviceLabel(DeviceRole::Coils, settings), "connect", EventSeverity::Info,
                   devices.coils->describe());
    return devices;
}

}  // namespace microsteer::pipeline
