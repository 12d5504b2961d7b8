#pragma once
// SIFT (Lowe 2004) for small images such as a ToF camera's 176 x 144 amplitude: a DoG scale space
// without the initial upsampling (the image is small and the detector must run at a few ms per
// frame), extrema refined to sub-pixel and sub-scale, low-contrast and edge responses rejected,
// dominant orientations from a 36-bin histogram, and the 4 x 4 x 8 descriptor with trilinear
// binning, normalised, clamped at 0.2 and normalised again. Every buffer is allocated in
// configure(); detect() allocates nothing. The layout of the computation follows OpenCV's
// implementation, which the benchmark runs beside this one as the peer.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "estimation/vision/gaussian_blur.hpp"
#include "estimation/vision/image_f32.hpp"

namespace robot::vision {

struct SiftParams {
  int max_features = 250;           // the strongest responses are kept
  int octaves = 0;                  // 0: as many as keep the smallest side >= 16 px (at most 5)
  int scales_per_octave = 3;
  double sigma = 1.6;
  double input_sigma = 0.5;         // blur already in the input image
  double contrast_threshold = 0.03; // on an image scaled to [0, 1], divided by scales_per_octave (OpenCV: 0.04)
  double edge_ratio = 10;
  int max_orientations = 2;         // per extremum (peaks >= 80 % of the highest)
};

struct SiftFeature {
  float x = 0, y = 0;        // input pixels
  float size = 0;            // scale sigma, input pixels
  float angle_rad = 0;
  float response = 0;        // |DoG| at the refined extremum
  std::int16_t octave = 0;
  std::array<float, 128> descriptor{};
};

class SiftDetector {
 public:
  void configure(int width, int height, const SiftParams& p = {});
  // image: width x height, values in [0, 1]. Returns the features (a view into this detector,
  // valid until the next call), strongest first.
  std::span<const SiftFeature> detect(const ImageF32& image) noexcept;
  const SiftParams& params() const { return p_; }
  int octaves() const { return octaves_; }
  std::size_t extrema_found() const { return extrema_found_; }

 private:
  struct Candidate {
    float x, y;          // octave pixels, refined
    float scale_sigma;   // octave pixels
    float response;
    std::int16_t octave, layer;
  };
  void build_pyramid(const ImageF32& image) noexcept;
  void find_extrema(int o) noexcept;
  bool refine(int o, int& layer, int& x, int& y, Candidate& c) const noexcept;
  int orientations(const Candidate& c, float* angles) const noexcept;
  void describe(const Candidate& c, float angle, SiftFeature& f) noexcept;

  SiftParams p_;
  int width_ = 0, height_ = 0, octaves_ = 0;
  std::vector<ImageF32> gauss_;  // octaves x (s + 3)
  std::vector<ImageF32> dog_;    // octaves x (s + 2)
  ImageF32 base_;
  GaussianBlur base_blur_;
  std::vector<GaussianBlur> level_blur_;  // s + 3 (index 0 unused)
  std::vector<Candidate> candidates_;     // capacity fixed at configure
  std::size_t n_candidates_ = 0, extrema_found_ = 0;
  std::vector<SiftFeature> features_;
  std::size_t n_features_ = 0;
  std::vector<float> hist_;  // descriptor histogram scratch (d + 2)^2 (n + 2)
};

}  // namespace robot::vision
