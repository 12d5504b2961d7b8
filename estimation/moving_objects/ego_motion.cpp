#include "estimation/moving_objects/ego_motion.hpp"

#include <algorithm>
#include <cmath>

namespace robot::moving_objects {

void EgoMotion::configure(int width, int height, const EgoMotionParams& p) {
  p_ = p;
  pyr_[0].configure(width, height, p.pyramid_levels);
  pyr_[1].configure(width, height, p.pyramid_levels);
  gft_.configure(width, height, p.corners);
  lk_.configure(p.lk);
  const int cells = std::max(1, p.corners.grid_cols * p.corners.grid_rows);
  const auto cap = static_cast<std::size_t>(((p.corners.max_corners + cells - 1) / cells) * cells);
  pts_.resize(cap);
  tracked_.resize(cap);
  from_.resize(cap);
  to_.resize(cap);
  status_.resize(cap);
  inlier_.resize(cap);
  robust_.configure(p.motion, static_cast<int>(cap));
  reset();
}

void EgoMotion::reset() {
  frames_ = 0;
  pairs_ = 0;
  est_ = {};
  robust_.reset();
}

const MotionEstimate& EgoMotion::step(const std::uint8_t* img, int stride, const ImageWindow* exclude) noexcept {
  cur_ ^= 1;
  pyr_[cur_].build(img, stride);
  ++frames_;
  est_ = {};
  pairs_ = 0;
  if (frames_ < 2) return est_;
  const vision::ImagePyramid& prev = pyr_[cur_ ^ 1];
  const auto corners = gft_.detect(prev.grad_x(0), prev.grad_y(0));
  std::size_t n = 0;
  for (const vision::CornerPoint& c : corners) {
    if (exclude && std::abs(c.x - exclude->cx) <= exclude->half_w && std::abs(c.y - exclude->cy) <= exclude->half_h) continue;
    if (n < pts_.size()) pts_[n++] = {c.x, c.y};
  }
  corners_ = static_cast<int>(n);
  lk_.track(prev, pyr_[cur_], {pts_.data(), n}, {tracked_.data(), n}, {status_.data(), n});
  for (std::size_t i = 0; i < n; ++i)
    if (status_[i] == vision::LkStatus::Ok) {
      from_[pairs_] = pts_[i];
      to_[pairs_] = tracked_[i];
      ++pairs_;
    }
  est_ = robust_.estimate(from(), to(), {inlier_.data(), pairs_});
  return est_;
}

}  // namespace robot::moving_objects
