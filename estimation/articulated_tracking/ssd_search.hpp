#pragma once
// Sum-of-squared-differences search of a rendered template in a grey image: the template (with a
// mask of the pixels the object covers) is compared at every integer displacement of a square
// window around the prediction, the minimum is refined to sub-pixel by a quadratic fit, and the
// measurement covariance comes from the shape of the SSD surface: its curvature at the minimum
// scaled by the residual per pixel, or the spread of the low-SSD positions when those reach further
// (a flat or ambiguous surface). A high minimum (the template matches nothing there) or a flat
// surface is what a feature hidden by something else looks like: it is flagged and its covariance
// inflated. The SSD is taken after removing the mean difference, so a change of brightness offset
// does not count. No allocation after configure().
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace robot::articulated {

struct SsdParams {
  int template_px = 11;               // odd
  int search_px = 39;                 // odd: displacements of +-(search_px - 1) / 2
  int max_search_px = 79;             // a wider window while the prediction is uncertain
  double pixel_noise_grey = 2.0;      // the floor of the residual per pixel (sensor noise)
  double covariance_floor_px = 0.2;   // added in quadrature: what the model's rendering cannot match
  double covariance_scale = 1.0;
  double low_ssd_chi2 = 4.0;          // positions this close to the minimum (in residual units) are "low"
  double occlusion_residual_ratio = 0.35;  // residual / template energy above this: high minimum
  double flat_fraction = 0.03;        // low positions covering more of the window than this: flat
  double occlusion_inflation = 400;   // covariance factor for a feature flagged as occluded
  int min_mask_pixels = 25;
};

struct SsdMatch {
  bool found = false;          // a minimum strictly inside the window
  bool occluded = false;       // flat surface or high minimum: covariance inflated
  bool flat = false, high_minimum = false;
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();  // from the template's place, px
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  double ssd_min = 0;
  double residual_ratio = 0;   // ssd_min / the template's own energy (0: perfect match)
  double low_fraction = 0;     // share of the window within low_ssd_chi2 of the minimum
  int mask_pixels = 0;
};

class SsdSearch {
 public:
  void configure(const SsdParams& p);
  const SsdParams& params() const { return p_; }
  // Template `tpl` and weights `mask` (template_px^2, row-major) placed with their centre at
  // integer pixel (cx, cy) of the image; searches displacements up to `radius` (<= max_search_px/2).
  SsdMatch search(const float* tpl, const float* mask, const std::uint8_t* image, int width, int height, int stride, int cx,
                  int cy, int radius);
  // The surface of the last search ((2 radius + 1)^2, row-major, +inf where the template left the image).
  const float* surface() const { return surface_.data(); }
  int last_radius() const { return radius_; }

 private:
  SsdParams p_;
  std::vector<float> tz_, w_, win_, surface_;
  int radius_ = 0;
};

}  // namespace robot::articulated
