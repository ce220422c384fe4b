// The detector on realistic frames (issue 15): 12-bit photon-counting camera, mottled and
// vignetted illumination, specks, stuck and out-of-focus beads. It must find every bead of the
// ground truth as on the clean frames, and its cap direction must follow the swimmers' headings
// with a confidence that means what it says (symmetric beads rarely claim a cap).

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "RealDataSets.h"
#include "microsteer/core/Angles.h"
#include "microsteer/sim/SimulatedRig.h"
#include "microsteer/sim/WorldPreset.h"
#include "microsteer/vision/BlobDetector.h"
#include "support/RealData.h"

namespace microsteer::vision {
namespace {

struct CapFigures {
    int beads{0};
    int found{0};
    double sum2_px{0.0};
    std::vector<double> swimmer_error_deg;    // every swimmer with a cap direction
    std::vector<double> confident_error_deg;  // those with confidence >= 0.99
    int swimmers{0};
    int passive{0};
    int passive_confident{0};  // symmetric beads that claim a cap with confidence >= 0.99
    double swimmer_confidence_sum{0.0};
    double passive_confidence_sum{0.0};

    double rmse() const { return std::sqrt(sum2_px / std::max(found, 1)); }
};

double percentile(std::vector<double> v, double q) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// One realistic frame per simulated second (fps 1), 12-bit or reduced to 8 bits.
CapFigures measureRealistic(bool eight_bit, int frames, double cap_contrast) {
    sim::SimulationSettings s;
    sim::applyWorldPreset(sim::WorldPreset::Realistic, s);
    s.fps = 1.0;
    s.distractor_count = 24;
    s.seed = 11;
    s.cap_contrast = cap_contrast;
    sim::SimulatedRig rig = sim::makeSimulatedRig(s);
    BlobDetector detector(DetectorSettings{});
    std::vector<Detection> dets;
    CapFigures f;
    const double a_px = s.bead_radius_um / s.um_per_px;
    for (int i = 0; i < frames; ++i) {
        Result<camera::FramePtr> frame = rig.camera->grab(std::chrono::milliseconds(2000));
        EXPECT_TRUE(frame.ok());
        cv::Mat image = (*frame)->image;
        EXPECT_EQ(image.type(), CV_16UC1);
        if (eight_bit)
            image.convertTo(image, CV_8U, 255.0 / 4095.0);
        EXPECT_TRUE(detector.detect(image, dets));
        for (const ParticleTruth& t : (*frame)->ground_truth->particles) {
            const PixelVec p = s.imageToLab().toPixels(t.position_um);
            const bool inside = p.x > 3 * a_px && p.y > 3 * a_px && p.x < s.width_px - 3 * a_px &&
                                p.y < s.height_px - 3 * a_px;
            if (t.kind == ParticleKind::Debris || !inside)
                continue;
            ++f.beads;
            const auto nearest = std::min_element(
                dets.begin(), dets.end(), [&](const Detection& a, const Detection& b) {
                    return (a.position_px - p).norm() < (b.position_px - p).norm();
                });
            if (nearest == dets.end() || (nearest->position_px - p).norm() > 2.0)
                continue;
            ++f.found;
            f.sum2_px += (nearest->position_px - p).squaredNorm();
            if (t.kind == ParticleKind::PassiveBead) {
                ++f.passive;
                f.passive_confident += nearest->cap_confidence >= 0.99 ? 1 : 0;
                f.passive_confidence_sum += nearest->cap_confidence;
                continue;
            }
            ++f.swimmers;
            f.swimmer_confidence_sum += nearest->cap_confidence;
            if (!nearest->cap_direction)
                continue;
            // cap_direction points away from the cap, i.e. along the heading (image axes).
            const double heading = ImageToLab::labAngleToImageAngle_rad(t.heading_rad);
            const double measured =
                std::atan2(nearest->cap_direction->y, nearest->cap_direction->x);
            const double error = std::abs(radToDeg(wrapAngle_rad(measured - heading)));
            f.swimmer_error_deg.push_back(error);
            if (nearest->cap_confidence >= 0.99)
                f.confident_error_deg.push_back(error);
        }
    }
    std::printf(
        "realistic %s, cap %.2f: %d beads, %d found, RMSE %.3f px; swimmers %d, with cap %zu "
        "(median error %.1f deg, p90 %.1f), confident %zu (median %.1f deg, p90 %.1f); "
        "passive %d, confident %d; mean confidence swimmers %.3f, passive %.3f\n",
        eight_bit ? "8-bit" : "12-bit", cap_contrast, f.beads, f.found, f.rmse(), f.swimmers,
        f.swimmer_error_deg.size(), percentile(f.swimmer_error_deg, 0.5),
        percentile(f.swimmer_error_deg, 0.9), f.confident_error_deg.size(),
        percentile(f.confident_error_deg, 0.5), percentile(f.confident_error_deg, 0.9), f.passive,
        f.passive_confident, f.swimmer_confidence_sum / std::max(f.swimmers, 1),
        f.passive_confidence_sum / std::max(f.passive, 1));
    return f;
}

void expectFoundAll(const CapFigures& f) {
    ASSERT_GT(f.beads, 300);
    EXPECT_GE(f.found, 0.99 * f.beads);
    EXPECT_LT(f.rmse(), 0.15);
    // Symmetric beads rarely claim a cap.
    EXPECT_LT(f.passive_confident, 0.05 * f.passive);
}

// A strong cap (60 % darker, as a thick evaporated metal cap shows) gives every swimmer a cap
// direction close to its heading; its confidence ranks swimmers above symmetric beads, but
// stays below 0.99: the offset floor measured on real symmetric beads (docs/tracking.md) is
// larger than what this cap moves the centroid.
void expectStrongCapsMeasured(const CapFigures& f) {
    EXPECT_GT(static_cast<double>(f.swimmer_error_deg.size()), 0.95 * f.swimmers);
    EXPECT_LT(percentile(f.swimmer_error_deg, 0.5), 10.0);
    EXPECT_LT(percentile(f.swimmer_error_deg, 0.9), 25.0);
    EXPECT_GT(f.swimmer_confidence_sum / f.swimmers,
              2.0 * f.passive_confidence_sum / std::max(f.passive, 1) + 0.05);
}

TEST(RealisticFramesDetection, TwelveBitFindsEveryBeadAndClaimsNoCapOnSymmetricOnes) {
    expectFoundAll(measureRealistic(false, 30, 0.18));
}

TEST(RealisticFramesDetection, EightBitFindsEveryBeadAndClaimsNoCapOnSymmetricOnes) {
    expectFoundAll(measureRealistic(true, 30, 0.18));
}

TEST(RealisticFramesDetection, StrongCapsGiveTheHeading) {
    for (const bool eight_bit : {false, true}) {
        const CapFigures f = measureRealistic(eight_bit, 30, 0.6);
        ASSERT_GT(f.beads, 300);
        EXPECT_GE(f.found, 0.99 * f.beads);
        EXPECT_LT(f.rmse(), 0.2);  // the strong cap pulls the centre a little
        expectStrongCapsMeasured(f);
    }
}

// The real bright-field colloids are symmetric: the confidence must not invent caps on them,
// neither from the 8-bit frames nor from the same frames as a 12-bit camera gives them.
TEST(RealisticFramesDetection, RealSymmetricBeadsClaimNoCap) {
    MICROSTEER_REQUIRE_REAL_DATA(data);
    BlobDetector detector(real_data::brightfieldSettings());
    const std::vector<cv::Mat> frames =
        real_data::readImages(data / "brightfield", "bf_%04d.png", 0, 35);
    int beads = 0;
    int confident = 0;
    std::vector<Detection> dets;
    for (const cv::Mat& f : frames) {
        for (const bool twelve : {false, true}) {
            cv::Mat image = f;
            if (twelve)
                f.convertTo(image, CV_16U, 4095.0 / 255.0);
            ASSERT_TRUE(detector.detect(image, dets));
            for (const Detection& d : dets) {
                ++beads;
                confident += d.cap_confidence >= 0.99 ? 1 : 0;
            }
        }
    }
    std::printf("brightfield: %d detections, %d claim a cap with confidence >= 0.99\n", beads,
                confident);
    EXPECT_GE(beads, 2 * 35 * 5);
    EXPECT_LT(confident, 0.05 * beads);
}

}  // namespace
}  // namespace microsteer::vision
