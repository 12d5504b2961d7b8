#include "estimation/path_following/key_image_map.hpp"

namespace robot::path_following {

double Segment::centroid_shift_px() const {
  if (points.empty()) return 0;
  double s = 0;
  for (const SegmentPoint& p : points) s += static_cast<double>(p.a.x() - p.b.x());
  return s / static_cast<double>(points.size());
}

Eigen::Isometry3d KeyImageMap::relative(int j, int k) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const int lo = std::min(j, k), hi = std::max(j, k);
  for (int i = lo + 1; i <= hi; ++i) {
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = keys[static_cast<std::size_t>(i)].R_prev;
    step.translation() = keys[static_cast<std::size_t>(i)].t_prev;
    T = T * step;
  }
  return j <= k ? T : T.inverse();
}

std::size_t KeyImageMap::bytes() const {
  std::size_t n = 0;
  for (const KeyImage& k : keys) n += k.grey.size() + sizeof(KeyImage);
  for (const Segment& s : segments) n += s.points.size() * sizeof(SegmentPoint) + sizeof(Segment);
  return n;
}

}  // namespace robot::path_following
