// Why the selected robot is lost (LostReason), and what the tracker does while it is lost: an
// object sitting where the robot should be is reported as Occluded and is never taken for the
// robot; a robot that simply fades is TooFaint; one that swims out of the frame is LeftView.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/RobotTracker.h"

namespace microsteer::vision {
namespace {

constexpr double kDt_s = 1.0 / 30.0;
constexpr double kRobotRadius_um = 2.35;
// The occluder: a passive bead 1.5× the robot's diameter (≈ 20 px, inside the detector's size
// range, so it is detected as a bead of its own).
constexpr double kOccluderRadius_um = 3.5;

class LostScene {
  public:
    LostScene() : renderer_(settings()), geo_(settings().imageToLab()) {}

    static sim::SimulationSettings settings() {
        sim::SimulationSettings s;
        s.width_px = 320;
        s.height_px = 240;
        return s;
    }
    double diameter_px() const { return 2.0 * kRobotRadius_um / settings().um_per_px; }

    // Renders the robot (when visible) and the occluder (when given).
    const cv::Mat& frame(const PixelVec* robot_px, const PixelVec* occluder_px) {
        GroundTruth truth;
        if (robot_px) {
            ParticleTruth r;
            r.kind = ParticleKind::Robot;
            r.position_um = geo_.toLab(*robot_px);
            r.radius_um = kRobotRadius_um;
            truth.particles.push_back(r);
        }
        if (occluder_px) {
            ParticleTruth o;
            o.id = 1;
            o.kind = ParticleKind::PassiveBead;
            o.position_um = geo_.toLab(*occluder_px);
            o.radius_um = kOccluderRadius_um;
            truth.particles.push_back(o);
        }
        renderer_.render(truth, image_);
        return image_;
    }

    // Selects the robot from a full-frame detection at `robot_px`.
    void select(RobotTracker& tracker, PixelVec robot_px) {
        BlobDetector full(DetectorSettings{});
        std::vector<Detection> dets;
        ASSERT_TRUE(full.detect(frame(&robot_px, nullptr), dets));
        ASSERT_TRUE(tracker.select(robot_px, dets, 5.0));
    }

  private:
    sim::BrightFieldRenderer renderer_;
    ImageToLab geo_;
    cv::Mat image_;
};

TEST(RobotTrackerLost, AnObjectSittingOnTheRobotIsOccludedAndNeverTakenForIt) {
    LostScene scene;
    const double d = scene.diameter_px();
    const PixelVec robot{150.3, 120.6};
    RobotTracker tracker(DetectorSettings{});
    scene.select(tracker, robot);
    double t = 0.0;
    for (int f = 0; f < 10; ++f, t += kDt_s) {
        ASSERT_EQ(tracker.update(scene.frame(&robot, nullptr), t).status, TrackStatus::Tracking);
    }

    // The occluder comes in from the left at 1 px/frame and stops with its centre 0.7 d from the
    // robot: outside the 0.5 d acceptance gate, inside one diameter. From the moment their
    // halos would merge (half a diameter between the edges), the robot is hidden under it.
    const double touch_px = d + kOccluderRadius_um / LostScene::settings().um_per_px;
    const double stop_px = 0.7 * d;
    double gap_px = 4.0 * d;
    const auto occluderAt = [&](double gap) { return robot - PixelVec{gap, 0.0}; };
    int frames_to_lost = 0;
    TrackUpdate u;
    do {
        gap_px = std::max(stop_px, gap_px - 1.0);
        const PixelVec occ = occluderAt(gap_px);
        const bool robot_visible = gap_px > touch_px;
        u = tracker.update(scene.frame(robot_visible ? &robot : nullptr, &occ), t);
        t += kDt_s;
        ASSERT_LT(++frames_to_lost, 200) << "never lost";
        if (robot_visible) {
            // Still distinct: tracked on the robot, not on the approaching bead (whose halo
            // pulls the centre by under a pixel at the closest, 1.7 d away).
            ASSERT_EQ(u.status, TrackStatus::Tracking) << "gap " << gap_px;
            ASSERT_LT((u.position_px - robot).norm(), 1.0) << "gap " << gap_px;
        } else if (u.status != TrackStatus::Lost) {
            // Hidden: coasting on the prediction, never jumping to the occluder.
            ASSERT_EQ(u.status, TrackStatus::Coasting) << "gap " << gap_px;
            ASSERT_LT((u.position_px - robot).norm(), 1.0);
        }
    } while (u.status != TrackStatus::Lost);
    EXPECT_EQ(u.reason, LostReason::Occluded);
    EXPECT_LT((u.position_px - robot).norm(), 1.0);

    // While it sits there the robot stays lost behind it: the occluder is within the
    // re-acquisition radius (2 d) and has a bead's size, yet it is never taken for the robot.
    for (int f = 0; f < 60; ++f, t += kDt_s) {
        const PixelVec occ = occluderAt(stop_px);
        u = tracker.update(scene.frame(nullptr, &occ), t);
        ASSERT_EQ(u.status, TrackStatus::Lost) << "frame " << f;
        ASSERT_EQ(u.reason, LostReason::Occluded) << "frame " << f;
    }

    // It leaves the way it came; the robot shows again and is re-acquired, on the robot.
    bool reacquired = false;
    for (int f = 0; f < 120 && !reacquired; ++f, t += kDt_s) {
        gap_px += 1.0;
        const PixelVec occ = occluderAt(gap_px);
        const bool robot_visible = gap_px > touch_px;
        u = tracker.update(scene.frame(robot_visible ? &robot : nullptr, &occ), t);
        if (u.status == TrackStatus::Tracking) {
            ASSERT_TRUE(robot_visible);
            EXPECT_LT((u.position_px - robot).norm(), 1.0);
            reacquired = true;
        } else {
            ASSERT_EQ(u.status, TrackStatus::Lost);
        }
    }
    EXPECT_TRUE(reacquired);
}

TEST(RobotTrackerLost, ARobotThatFadesIsTooFaint) {
    LostScene scene;
    const PixelVec robot{160.4, 110.2};
    RobotTracker tracker(DetectorSettings{});
    scene.select(tracker, robot);
    double t = 0.0;
    for (int f = 0; f < 5; ++f, t += kDt_s)
        ASSERT_EQ(tracker.update(scene.frame(&robot, nullptr), t).status, TrackStatus::Tracking);
    TrackUpdate u;
    int coasting = 0;
    for (int f = 0; f < 40; ++f, t += kDt_s) {
        u = tracker.update(scene.frame(nullptr, nullptr), t);
        coasting += u.status == TrackStatus::Coasting ? 1 : 0;
    }
    // Coasts for max_coast_s (0.5 s = 15 frames at 30 fps), then lost with nothing there.
    EXPECT_NEAR(coasting, 15, 1);
    EXPECT_EQ(u.status, TrackStatus::Lost);
    EXPECT_EQ(u.reason, LostReason::TooFaint);
}

TEST(RobotTrackerLost, ARobotThatSwimsOutOfTheFrameLeftTheView) {
    LostScene scene;
    PixelVec robot{260.0, 100.5};
    RobotTracker tracker(DetectorSettings{});
    scene.select(tracker, robot);
    double t = 0.0;
    TrackUpdate u;
    for (int f = 0; f < 80; ++f, t += kDt_s) {
        u = tracker.update(scene.frame(&robot, nullptr), t);
        if (u.status == TrackStatus::Lost)
            break;
        robot += PixelVec{2.0, 0.0};  // 60 px/s to the right, out through the right edge
    }
    ASSERT_EQ(u.status, TrackStatus::Lost);
    EXPECT_EQ(u.reason, LostReason::LeftView);
    EXPECT_GT(u.position_px.x, LostScene::settings().width_px - 1);
}

}  // namespace
}  // namespace microsteer::vision
