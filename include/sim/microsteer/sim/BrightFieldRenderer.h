#pragma once
// Turns the world's ground truth into a bright-field camera image: uneven illumination, each
// bead a dark disc with a bright halo (and its Janus cap darker on one side), debris, then shot
// and read noise. Every bead is drawn from an analytic radial profile evaluated at each pixel
// centre of a small patch, so its true centre is exactly the ground-truth position (origin at
// the centre of pixel (0,0), x = column, y = row) to far better than 0.1 px.
//
// Cost: the illumination and a large table of Gaussian noise are computed once; a frame is
// one copy of the illumination, a few small patches and one vectorised pass that adds noise and
// converts to 8 bits. Nothing is allocated per frame once `out` has the right size.

#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/sim/BeadProfile.h"
#include "microsteer/sim/CameraResponse.h"
#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

class BrightFieldRenderer {
  public:
    explicit BrightFieldRenderer(const SimulationSettings& settings);

    // Renders into `out`, which is (re)allocated only if it is not of the image size and type
    // (CV_8UC1, or CV_16UC1 holding 0..4095 with camera_bit_depth 12).
    void render(const GroundTruth& truth, cv::Mat& out);

    // The illumination (grey levels, before noise) at a pixel: what a bead-free image shows.
    float illumination_DN(int column, int row) const;

  private:
    void drawBead(const ParticleTruth& particle);
    void drawDebris(const ParticleTruth& particle);
    void finish(cv::Mat& out);
    template <class Pixel>
    void finishRows(cv::Mat& out);

    int width_px_;
    int height_px_;
    ImageToLab geometry_;
    double noise_scale_;
    double cap_contrast_;
    // Optics, in pixels, after defocus.
    CameraResponse response_;
    BeadLook bead_look_;  // the moving beads' optics (radius and cap set per particle)
    double edge_sigma_px_;
    double contrast_;  // 1 in focus, smaller out of focus
    std::vector<float> illumination_;
    std::vector<float> work_;
    std::vector<std::int8_t> noise_table_;  // N(0,1) * 16, sampled at a random offset per row
    std::mt19937_64 rng_;
};

}  // namespace microsteer::sim
