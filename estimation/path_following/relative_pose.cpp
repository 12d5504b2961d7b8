#include "estimation/path_following/relative_pose.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace robot::path_following {

void estimate_relative_pose(const PinholeCamera& cam, std::span<const Eigen::Vector2d> a, std::span<const Eigen::Vector2d> b,
                            const RelativePoseParams& p, RelativePose& out) {
  const std::size_t n = a.size();
  out.reset(n);
  if (n < 8 || b.size() != n) return;
  std::vector<cv::Point2d> pa(n), pb(n);
  for (std::size_t i = 0; i < n; ++i) {
    pa[i] = {a[i].x(), a[i].y()};
    pb[i] = {b[i].x(), b[i].y()};
  }
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::Mat mask;
  cv::UsacParams up;
  up.confidence = p.confidence;
  up.maxIterations = p.max_iterations;
  up.threshold = p.inlier_threshold_px;
  up.score = cv::SCORE_METHOD_MAGSAC;
  up.loMethod = cv::LOCAL_OPTIM_SIGMA;
  up.sampler = cv::SAMPLING_UNIFORM;
  up.isParallel = false;
  up.randomGeneratorState = 12345;  // deterministic: the same frames give the same map
  cv::Mat E;
  try {
    E = cv::findEssentialMat(pa, pb, K, K, cv::noArray(), cv::noArray(), mask, up);
  } catch (const cv::Exception&) {
    return;
  }
  if (E.rows != 3 || E.cols != 3) return;
  cv::Mat Rcv, tcv;
  const int front = cv::recoverPose(E, pa, pb, K, Rcv, tcv, mask);
  if (front < 5) return;
  cv::cv2eigen(Rcv, out.R);
  cv::cv2eigen(tcv, out.t);
  out.t.normalize();
  out.inliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out.inlier[i] = mask.at<std::uint8_t>(static_cast<int>(i)) != 0 ? 1 : 0;
    out.inliers += out.inlier[i];
  }
  finish_two_view(cam, a, b, p, out);  // triangulation and checks shared with the 8-point solver
}

}  // namespace robot::path_following
