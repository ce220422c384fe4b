#pragma once
// Every setting of a session, in one value: the same JSON the CLI's --config takes and the
// GUI's Session > Export writes (see pipeline/SettingsJson.h).

#include <optional>
#include <string>

#include "microsteer/camera/GenicamSettings.h"
#include "microsteer/coils/CurrentLimits.h"
#include "microsteer/control/ControllerSettings.h"
#include "microsteer/pipeline/FieldModeSettings.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/DetectorSettings.h"

namespace microsteer::pipeline {

struct SourceSettings {
    // "sim" | "opencv:N" | "opencv:<pipeline>" | "file:PATH" | "images:PATTERN" | "genicam:ID"
    std::string spec{"sim"};
    // Micrometres per pixel for real cameras (the simulator knows its own).
    double um_per_px{0.345};
    // Frames per second for image sequences (timestamps), 0 = the source's own.
    double fps{0.0};
    // Recorded sources (file:, images:, replay:) handed to the loop at the rate they were
    // filmed rather than as fast as they can be read (the desktop app sets this).
    bool play_at_frame_rate{false};
    // Exposure, gain, frame rate and ROI for a genicam: source (unset = the camera's own).
    camera::GenicamSettings genicam{};
};

struct CoilSettings {
    // "sim" | "tty:/dev/ttyACM0" | "usb:VID:PID[:serial]"
    std::string spec{"sim"};
    std::string protocol{"v1"};  // "v1" | "serialtransfer" | "serialtransfer-main2"
    int baud{0};  // 0: the protocol's default (v1 115200, serialtransfer 500000, main2 115200)
    std::string calibration_file;  // empty: ideal Helmholtz pairs
    coils::CurrentLimits limits{};
    double camera_rotation_deg{0.0};  // image axes -> coil axes
    bool camera_mirror{false};
    // SerialTransfer firmware: per coil, the current at duty 1 (the calibration file's
    // "full_scale_A" wins when it has one; docs/coils.md, "Duty cycle").
    CoilCurrents_A full_scale_A{5.0, 5.0, 5.0, 5.0, 5.0, 5.0};
};

// Where the detector settings come from (see pipeline/StartupTracking.h).
enum class DetectorOrigin {
    Defaults = 1,  // never chosen: a real source starts with settings estimated from its frame
    Estimated,     // estimated from a frame of `detector_source`
    Chosen,        // set by the user: the Tracking panel, or a settings file
};

struct TrackingSettings {
    vision::DetectorSettings detector{};
    DetectorOrigin detector_origin{DetectorOrigin::Defaults};
    // The source (SourceSettings::spec) the detector settings were estimated or chosen for;
    // empty: any source (a settings file given on purpose).
    std::string detector_source{};
    double select_radius_um{10.0};          // a click selects the nearest robot within this
    double max_coast_s{0.5};                // robot not found for longer: lost, field off
    double full_detection_interval_s{0.1};  // how often everything in view is detected
    // The fastest a particle in view swims: the tracker of everything in view links a
    // detection to one up to three times this far away between two detection passes. A fact
    // about the sample, not the simulator: with the simulated microscope the world's
    // simulation.speed_um_s counts as well, when larger.
    double max_speed_um_s{8.0};
    // Side of the square the selected robot is searched in, around its predicted position.
    // Larger follows faster or jerkier motion at more cost per frame; unset: four robot
    // diameters (18.8 µm for a 4.7 µm bead).
    std::optional<double> roi_size_um{};
};

struct LoopThreadSettings {
    // Ask for SCHED_FIFO for the loop thread, the capture thread and an amplifier's I/O thread;
    // without the permission they keep normal priority and the loop reports why.
    bool realtime_priority{true};
    // 2..98: the capture thread gets one less, an amplifier's I/O thread one more.
    int loop_priority{20};
};

struct PipelineSettings {
    SourceSettings source{};
    sim::SimulationSettings simulation{};
    TrackingSettings tracking{};
    control::ControllerSettings control{};
    CoilSettings coils{};
    LoopThreadSettings loop{};
    FieldModeSettings field{};  // what the loop does with the coils (docs/control.md)
};

}  // namespace microsteer::pipeline
