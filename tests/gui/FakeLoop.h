#pragma once
// A LoopPort with no physics: serves a snapshot the test builds and records every command,
// so view and window behaviour can be checked exactly.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <memory>
#include <optional>
#include <vector>

#include "LoopPort.h"

namespace microsteer::ui::test {

class FakeLoop : public LoopPort {
  public:
    std::shared_ptr<const pipeline::LoopSnapshot> latestSnapshot() const override {
        return snapshot;
    }
    // Running on the test's snapshot unless a test says otherwise (port_state or a failing
    // restart); a restart completes at once, as if the devices opened instantly.
    PortState state() const override {
        PortState s = port_state;
        s.has_first_snapshot = s.has_first_snapshot || snapshot != nullptr;
        return s;
    }
    void selectRobotAt(PixelVec point_px, double radius_px) override {
        selected_px = point_px;
        select_radius_px = radius_px;
    }
    void clearSelection() override { ++clear_selection_count; }
    void setTarget(LabVec_um target_um) override { target = target_um; }
    void setPath(std::vector<LabVec_um> path_um) override { path = std::move(path_um); }
    void clearGoal() override { ++clear_goal_count; }
    void arm() override { armed = true; }
    void disarm() override { armed = false; }
    void emergencyStop() noexcept override {
        armed = false;
        ++emergency_stop_count;
    }
    void stop() override { ++stop_count; }
    void requestStop() override {
        ++stop_count;
        port_state.loop = PortState::Loop::Stopped;
        ++port_state.revision;
    }
    void cancelRestart() override { ++cancel_count; }
    pipeline::PipelineSettings settings() const override { return session; }
    void applyControllerSettings(const control::ControllerSettings& s) override {
        session.control = s;
    }
    void applyFieldMode(const pipeline::FieldModeSettings& s,
                        std::shared_ptr<const pipeline::FieldScript> script) override {
        session.field = s;
        field_script = std::move(script);
        ++field_mode_count;
    }
    void applyTrackingSettings(const pipeline::TrackingSettings& s) override {
        session.tracking = s;
    }
    void restart(const pipeline::PipelineSettings& s) override {
        // Like the real port: the new settings are the session's even when opening fails.
        session = s;
        ++restart_count;
        restarts.push_back(s);
        port_state.source_spec = s.source.spec;
        port_state.coil_spec = s.coils.spec;
        ++port_state.revision;
        if (restart_error) {
            port_state.loop = PortState::Loop::Failed;
            port_state.failure =
                DeviceFailure{restart_failing_device,
                              restart_failing_device == pipeline::DeviceRole::Coils ? s.coils.spec
                                                                                    : s.source.spec,
                              restart_error->message};
            return;
        }
        port_state.loop = PortState::Loop::Running;
        port_state.failure.reset();
    }

    pipeline::PipelineSettings session;
    std::shared_ptr<const pipeline::FieldScript> field_script;  // the last one applied
    int field_mode_count{0};
    int restart_count{0};
    // Every restart's settings, oldest first; set restart_error to make restarts fail.
    std::vector<pipeline::PipelineSettings> restarts;
    std::optional<Error> restart_error;
    pipeline::DeviceRole restart_failing_device{pipeline::DeviceRole::Source};
    PortState port_state{PortState::Loop::Running, "sim", "sim", true, {}, {}, false, 1};
    int cancel_count{0};

    std::shared_ptr<const pipeline::LoopSnapshot> snapshot;
    std::optional<PixelVec> selected_px;
    double select_radius_px{0.0};
    int clear_selection_count{0};
    std::optional<LabVec_um> target;
    std::vector<LabVec_um> path;
    int clear_goal_count{0};
    bool armed{false};
    int emergency_stop_count{0};
    int stop_count{0};
};

// A mid-grey 640x480 frame with dark beads at the given positions (image px).
inline std::shared_ptr<const pipeline::LoopSnapshot> makeSnapshot(
    const std::vector<PixelVec>& beads_px, double um_per_px = 0.5) {
    auto frame = std::make_shared<camera::Frame>();
    frame->image = cv::Mat(480, 640, CV_8UC1, cv::Scalar(160));
    auto snapshot = std::make_shared<pipeline::LoopSnapshot>();
    int id = 0;
    for (const PixelVec& b : beads_px) {
        cv::circle(frame->image, cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)), 7,
                   cv::Scalar(20), cv::FILLED);
        ParticleRecord r;
        r.particle = id++;
        r.x_px = b.x;
        r.y_px = b.y;
        snapshot->particles.push_back(r);
    }
    snapshot->frame = frame;
    snapshot->image_to_lab = ImageToLab(um_per_px, 480);
    snapshot->simulation = true;
    snapshot->source_description = "fake source";
    return snapshot;
}

}  // namespace microsteer::ui::test
