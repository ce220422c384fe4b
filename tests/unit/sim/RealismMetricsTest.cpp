// The realism figures (background power spectrum, bead radial profile) measure what they say,
// and the `realistic` world's background matches the real bright-field frames.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/RealismMetrics.h"
#include "microsteer/sim/SimulatedRig.h"
#include "microsteer/sim/WorldPreset.h"
#include "support/RealData.h"

namespace microsteer::sim {
namespace {

TEST(RealismMetrics, WhiteNoiseHasItsVarianceInEveryRing) {
    cv::Mat image(512, 512, CV_64F);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal(100.0, 2.0);  // 2 % relative rms
    for (int r = 0; r < image.rows; ++r)
        for (int c = 0; c < image.cols; ++c)
            image.at<double>(r, c) = normal(rng);
    BackgroundSpectrum spectrum(64);
    EXPECT_EQ(spectrum.add(image, {}, 0.0), 64);
    EXPECT_NEAR(spectrum.relativeRms(), 0.02, 0.001);
    const std::vector<double> power = spectrum.power();
    // The lowest ring sits next to the removed mean, which the window spreads into it: it
    // reads low (by ~20 %), the same on every image measured.
    EXPECT_NEAR(power.front(), 4e-4, 1.2e-4);
    for (std::size_t i = 1; i < power.size(); ++i)
        EXPECT_NEAR(power[i], 4e-4, 0.4e-4) << "ring " << i;
}

TEST(RealismMetrics, TilesNearAParticleAreSkipped) {
    const cv::Mat image(256, 256, CV_8UC1, cv::Scalar(100));
    BackgroundSpectrum spectrum(128);
    const std::vector<PixelVec> one{PixelVec{10.0, 10.0}};
    EXPECT_EQ(spectrum.add(image, one, 20.0), 3);
    EXPECT_EQ(spectrum.add(image, one, 200.0), 0);
    EXPECT_EQ(spectrum.tiles(), 3);
}

TEST(RealismMetrics, ProfileOfARenderedBeadIsTheDarkDiscAndItsRing) {
    SimulationSettings s;
    s.width_px = 200;
    s.height_px = 200;
    s.noise_scale = 0.0;
    s.cap_contrast = 0.0;
    BrightFieldRenderer renderer(s);
    GroundTruth truth;
    ParticleTruth p;
    p.kind = ParticleKind::PassiveBead;
    p.radius_um = s.bead_radius_um;
    p.position_um = s.imageToLab().toLab(PixelVec{100.3, 99.6});
    truth.particles.push_back(p);
    cv::Mat frame;
    renderer.render(truth, frame);
    RadialProfile profile(0.125, 2.5);
    profile.add(frame, PixelVec{100.3, 99.6}, s.bead_radius_um / s.um_per_px);
    ASSERT_EQ(profile.beads(), 1);
    const std::vector<double> q = profile.profile();
    EXPECT_NEAR(q[2], 0.45, 0.03);  // rho = 0.25 a: the disc transmits 45 %
    EXPECT_GT(q[10], 1.1);          // rho = 1.25 a: the bright ring
    EXPECT_NEAR(q.back(), 1.0, 0.01);
}

// The figures of docs/simulation.md: every ring of the realistic world's background spectrum
// is within a factor of two of the real frames', the default world's is not.
TEST(RealismMetrics, RealisticBackgroundMatchesRealBrightField) {
    MICROSTEER_REQUIRE_REAL_DATA(data);
    const std::filesystem::path dir = data / "brightfield";
    std::ifstream csv(dir / "reference_trackpy_brightfield_ring.csv");
    ASSERT_TRUE(csv);
    std::vector<std::vector<PixelVec>> beads(10);
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
        std::stringstream f(line);
        double frame = 0, particle = 0, x = 0, y = 0;
        char comma = 0;
        f >> frame >> comma >> particle >> comma >> x >> comma >> y;
        if (frame < 10)
            beads[static_cast<std::size_t>(frame)].push_back(PixelVec{x, y});
    }
    BackgroundSpectrum real;
    for (int i = 0; i < 10; ++i) {
        std::ostringstream name;
        name << "bf_000" << i << ".png";
        const cv::Mat image = cv::imread((dir / name.str()).string(), cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(image.empty());
        real.add(image, beads[static_cast<std::size_t>(i)], 3.5 * 1.06 / 0.1519);
    }
    const auto simulated = [](WorldPreset preset) {
        SimulationSettings s;
        applyWorldPreset(preset, s);
        SimulatedRig rig = makeSimulatedRig(s);
        BackgroundSpectrum spectrum;
        for (int i = 0; i < 5; ++i) {
            Result<camera::FramePtr> f = rig.camera->grab(std::chrono::milliseconds(1000));
            std::vector<PixelVec> positions;
            for (const ParticleTruth& p : (*f)->ground_truth->particles)
                positions.push_back(s.imageToLab().toPixels(p.position_um));
            spectrum.add((*f)->image, positions, 3.5 * s.bead_radius_um / s.um_per_px);
        }
        return spectrum.power();
    };
    const std::vector<double> want = real.power();
    const std::vector<double> realistic = simulated(WorldPreset::Realistic);
    const std::vector<double> clean = simulated(WorldPreset::Default);
    int clean_misses = 0;
    for (std::size_t i = 0; i < want.size(); ++i) {
        EXPECT_GT(realistic[i], 0.5 * want[i]) << "ring " << i;
        EXPECT_LT(realistic[i], 2.0 * want[i]) << "ring " << i;
        clean_misses += clean[i] < 0.5 * want[i] ? 1 : 0;
    }
    EXPECT_GE(clean_misses, 2);
}

}  // namespace
}  // namespace microsteer::sim
