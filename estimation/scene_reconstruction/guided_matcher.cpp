#include "estimation/scene_reconstruction/guided_matcher.hpp"

#include <algorithm>
#include <cmath>

namespace robot::scene {

void GuidedMatcher::configure(const GuidedMatchParams& p, int max_queries, int max_candidates, int width, int height) {
  p_ = p;
  width_ = width;
  height_ = height;
  cell_ = std::max(8, static_cast<int>(std::ceil(p.max_image_speed_px)));
  cols_ = (width + cell_ - 1) / cell_;
  rows_ = (height + cell_ - 1) / cell_;
  cell_start_.assign(static_cast<std::size_t>(cols_ * rows_), -1);
  cell_next_.assign(static_cast<std::size_t>(max_candidates), -1);
  hyp_.assign(static_cast<std::size_t>(p.max_hypotheses), Hypothesis{});
  assigned_.assign(static_cast<std::size_t>(max_queries), -1);
  assigned_.clear();
  assigned_.reserve(static_cast<std::size_t>(max_queries));
  cost_of_query_.assign(static_cast<std::size_t>(max_queries), 0.0F);
  candidate_used_.assign(static_cast<std::size_t>(max_candidates), 0);
}

std::span<const std::int32_t> GuidedMatcher::match(std::span<const MatchQuery> queries, std::span<const MatchCandidate> cands,
                                                   const std::uint8_t* image, int stride) {
  const std::size_t nq = std::min(queries.size(), assigned_.capacity());
  const std::size_t nc = std::min(cands.size(), cell_next_.size());
  assigned_.assign(nq, -1);
  std::fill(cell_start_.begin(), cell_start_.end(), -1);
  for (std::size_t j = 0; j < nc; ++j) {
    const int cx = std::clamp(static_cast<int>(cands[j].px.x()) / cell_, 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(cands[j].px.y()) / cell_, 0, rows_ - 1);
    std::int32_t& head = cell_start_[static_cast<std::size_t>(cy * cols_ + cx)];
    cell_next_[j] = head;
    head = static_cast<std::int32_t>(j);
  }
  const float r = static_cast<float>(p_.max_image_speed_px), r2 = r * r;
  const int h = p_.patch_half_px;
  const float sad_norm = 1.0F / (255.0F * 4.0F * static_cast<float>(h * h));
  n_hyp_ = 0;
  for (std::size_t i = 0; i < nq; ++i) {
    const MatchQuery& q = queries[i];
    const int qx = static_cast<int>(q.last_px.x()) / cell_, qy = static_cast<int>(q.last_px.y()) / cell_;
    for (int cy = std::max(0, qy - 1); cy <= std::min(rows_ - 1, qy + 1); ++cy)
      for (int cx = std::max(0, qx - 1); cx <= std::min(cols_ - 1, qx + 1); ++cx)
        for (std::int32_t j = cell_start_[static_cast<std::size_t>(cy * cols_ + cx)]; j >= 0; j = cell_next_[static_cast<std::size_t>(j)]) {
          const MatchCandidate& c = cands[static_cast<std::size_t>(j)];
          if ((c.px - q.last_px).squaredNorm() > r2) continue;  // faster than the image can move
          float cost = static_cast<float>(p_.w_prediction) * (c.px - q.predicted_px).squaredNorm() / r2;
          if (q.epipolar_line.squaredNorm() > 0) {
            const double d = std::abs(q.epipolar_line.x() * c.ideal.x() + q.epipolar_line.y() * c.ideal.y() + q.epipolar_line.z());
            cost += static_cast<float>(p_.w_epipolar * d) / r;
          }
          if (cost >= p_.max_cost) continue;  // the SAD cannot make it cheaper
          const int u = static_cast<int>(c.px.x()), v = static_cast<int>(c.px.y());
          if (u - h < 0 || v - h < 0 || u + h > width_ || v + h > height_) continue;
          int sad = 0;
          const std::uint8_t* pp = q.patch->data();
          const std::uint8_t* row = image + static_cast<std::ptrdiff_t>(v - h) * stride + (u - h);
          for (int y = 0; y < 2 * h; ++y, row += stride, pp += 2 * h)
            for (int x = 0; x < 2 * h; ++x) sad += std::abs(static_cast<int>(row[x]) - static_cast<int>(pp[x]));
          cost += static_cast<float>(p_.w_sad) * static_cast<float>(sad) * sad_norm;
          if (cost >= p_.max_cost || n_hyp_ >= hyp_.size()) continue;
          hyp_[n_hyp_++] = {cost, static_cast<std::int32_t>(i), j};
        }
  }
  std::sort(hyp_.begin(), hyp_.begin() + static_cast<std::ptrdiff_t>(n_hyp_), [](const Hypothesis& a, const Hypothesis& b) {
    return a.cost < b.cost || (a.cost == b.cost && (a.query < b.query || (a.query == b.query && a.candidate < b.candidate)));
  });
  std::fill(candidate_used_.begin(), candidate_used_.begin() + static_cast<std::ptrdiff_t>(nc), 0);
  for (std::size_t k = 0; k < n_hyp_; ++k) {
    const Hypothesis& hy = hyp_[k];
    if (assigned_[static_cast<std::size_t>(hy.query)] >= 0 || candidate_used_[static_cast<std::size_t>(hy.candidate)]) continue;
    assigned_[static_cast<std::size_t>(hy.query)] = hy.candidate;
    cost_of_query_[static_cast<std::size_t>(hy.query)] = hy.cost;
    candidate_used_[static_cast<std::size_t>(hy.candidate)] = 1;
  }
  return {assigned_.data(), assigned_.size()};
}

}  // namespace robot::scene
