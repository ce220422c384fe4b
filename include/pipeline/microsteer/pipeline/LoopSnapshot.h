#pragma once
// What observers (the GUI, tests) see of the loop: the newest processed frame with everything
// the loop knew about it. Published as std::shared_ptr<const LoopSnapshot>; never changed
// after publication.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "microsteer/camera/Frame.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/core/ParticleRecord.h"
#include "microsteer/core/Telemetry.h"
#include "microsteer/pipeline/FrameCalibration.h"
#include "microsteer/pipeline/LoopFault.h"
#include "microsteer/pipeline/SessionTiming.h"

namespace microsteer::pipeline {

struct LoopStatistics {
    std::uint64_t frames_processed{0};
    std::uint64_t frames_dropped{0};  // by the capture slot (loop slower than the camera)
                                      // plus what the source itself dropped
    double fps{0.0};                  // processed frames per second of the frames' own
                                      // timestamps, over the last second (FrameRateMeter)
    double latency_ms_median{0.0};    // frame available -> coil command, recent window
    double latency_ms_p99{0.0};
    SessionTimingFigures session{};  // since the loop started: tail latency, largest gap
};

// A rectangle of the image in pixel coordinates (origin at the centre of pixel (0,0)), so
// pixel (x, y)'s square runs from x - 0.5 to x + 0.5.
struct PixelRect {
    PixelVec top_left_px{};
    PixelVec size_px{};
};

struct LoopSnapshot {
    camera::FramePtr frame;
    TelemetrySample telemetry{};
    ImageToLab image_to_lab{1.0, 1};

    // Everything in view with stable identities (may lag the frame by one detection pass).
    std::vector<ParticleRecord> particles;
    // The selected robot's recent positions, oldest first.
    std::vector<PixelVec> trail_px;
    // Where the selected robot was searched for in this frame; unset without a selection.
    std::optional<PixelRect> search_region_px;
    // The path as the controller follows it (resampled nodes), and a planned detour.
    std::vector<LabVec_um> path_nodes_um;
    std::vector<LabVec_um> planned_path_um;
    // The user's final target (the end of the path, or the clicked target).
    std::optional<LabVec_um> goal_um;
    // Obstacles the planner avoids (other particles, debris), with their inflated radius.
    std::vector<LabVec_um> obstacles_um;
    double obstacle_radius_um{0.0};

    coils::CoilStatus coils{};
    LoopStatistics statistics{};

    bool simulation{false};
    std::string source_description;
    std::string coil_description;
    // How the loop's threads are scheduled (real-time priority or not, and why); empty in
    // lockstep, which has no threads of its own.
    std::string scheduling;
    // The latest thing the user should know (a fault, a lost robot), empty when all is well.
    std::string message;
    // The fault that keeps the field off until the next Arm (LoopCore::fault()).
    std::optional<LoopFault> fault;
    // The latest calibrate-frame of this loop (running or finished); unset before the first.
    std::optional<FrameCalibrationStatus> frame_calibration;
    // The loop's last snapshot: the source ended or failed, or the loop was stopped; no
    // newer one will follow (so an observer can tell "ended" from "stalled").
    bool loop_ended{false};
};

}  // namespace microsteer::pipeline
