#pragma once
// Numbers that say how much a frame looks like a real bright-field frame, computed the same
// way on real and on simulated images (microsteer-cli realism; docs/simulation.md
// "Realistic frames"):
// - the background's radially averaged spatial power spectrum: square tiles that hold no
//   known particle, as relative intensity (I / tile mean − 1), Hann-windowed, |FFT|² / Σw²
//   averaged in rings of spatial frequency (cycles/px). White noise of relative rms σ gives
//   σ² in every ring; illumination structure raises the low rings.
// - a bead's radial intensity profile: the mean intensity in rings around its centre, over the
//   local background (the median of the ring between 2.5 and 3.5 radii), against ρ / radius.

#include <opencv2/core/mat.hpp>

#include <span>
#include <vector>

#include "microsteer/core/Vec2.h"

namespace microsteer::sim {

class BackgroundSpectrum {
  public:
    // Tiles of `tile_px` (a power of two) side; ring edges in cycles/px, octaves from
    // 1/tile_px up to the Nyquist corner.
    explicit BackgroundSpectrum(int tile_px = 128);

    // Adds every tile of `grey` (any depth, one channel) that stays `clearance_px` away from
    // each of `particles_px`. Returns how many tiles were used.
    int add(const cv::Mat& grey, std::span<const PixelVec> particles_px, double clearance_px);

    int tiles() const { return tiles_; }
    // Ring i spans [edges()[i], edges()[i+1]) cycles/px; power()[i] its mean (0 if no tile).
    const std::vector<double>& edges() const { return edges_; }
    std::vector<double> power() const;
    // RMS of the relative intensity over the used tiles (before windowing).
    double relativeRms() const;

  private:
    int tile_px_;
    std::vector<double> edges_;
    std::vector<int> ring_of_bin_;  // tile_px × tile_px, −1 for the DC term
    std::vector<double> sum_;
    std::vector<double> count_;
    cv::Mat window_;
    double window_power_{0.0};
    double variance_sum_{0.0};
    int tiles_{0};
};

class RadialProfile {
  public:
    // Samples at ρ / radius = 0, step, 2 step, ... up to `max_over_radius`.
    explicit RadialProfile(double step = 0.125, double max_over_radius = 2.5);

    // Adds one bead at `centre_px` of `radius_px`; ignored when its background ring leaves
    // the image.
    void add(const cv::Mat& grey, PixelVec centre_px, double radius_px);

    int beads() const { return beads_; }
    double step() const { return step_; }
    // Mean intensity over the local background at ρ / radius = i · step (1 = background).
    std::vector<double> profile() const;

  private:
    double step_;
    std::vector<double> sum_;
    std::vector<double> count_;
    int beads_{0};
};

}  // namespace microsteer::sim
