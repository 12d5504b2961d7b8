#include "estimation/moving_objects/particle_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace robot::moving_objects {

const char* to_string(TrackState s) {
  switch (s) {
    case TrackState::Searching: return "searching";
    case TrackState::Tracking: return "tracking";
    case TrackState::Lost: return "lost";
  }
  return "?";
}

namespace {
void transfer(const Eigen::Matrix3d& H, float& x, float& y) {
  const double w = H(2, 0) * x + H(2, 1) * y + H(2, 2);
  if (w <= 1e-9) return;
  const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w, v = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w;
  x = static_cast<float>(u);
  y = static_cast<float>(v);
}
}  // namespace

void ParticleTracker::configure(int width, int height, const ParticleTrackerParams& p) {
  p_ = p;
  w_ = width;
  h_ = height;
  particles_.assign(static_cast<std::size_t>(std::max(p.particles, 8)), {});
  spare_ = particles_;
  cumulative_.assign(particles_.size(), 0.0);
  reset();
}

void ParticleTracker::reset() {
  rng_.reseed(p_.seed);
  has_model_ = false;
  model_ = {};
  est_ = {};
  last_t_ = -1;
  candidate_frames_ = 0;
  miss_s_ = lost_s_ = 0;
  last_dt_ = 0.08;
  occluder_ = {};
  occ_vx_ = occ_vy_ = 0;
  occluder_left_s_ = doubt_s_ = 0;
  anchor_ = {};
  anchor_vx_ = anchor_vy_ = 0;
  has_anchor_ = false;
}

void ParticleTracker::set_window_size(float half_w, float half_h) noexcept {
  half_w_ = std::clamp(half_w, p_.min_half_px, p_.max_half_w_px);
  half_h_ = std::clamp(half_h, p_.min_half_px, p_.max_half_h_px);
  est_.window.half_w = half_w_;
  est_.window.half_h = half_h_;
}

void ParticleTracker::start_track(const ImageWindow& win, const AppearanceHistogram& h) noexcept {
  half_w_ = std::clamp(win.half_w, p_.min_half_px, p_.max_half_w_px);
  half_h_ = std::clamp(win.half_h, p_.min_half_px, p_.max_half_h_px);
  const float w0 = 1.0F / static_cast<float>(particles_.size());
  for (Particle& q : particles_) {
    q.x = win.cx + static_cast<float>(rng_.normal()) * 0.25F * half_w_;
    q.y = win.cy + static_cast<float>(rng_.normal()) * 0.25F * half_h_;
    q.vx = static_cast<float>(rng_.normal() * 10.0);
    q.vy = static_cast<float>(rng_.normal() * 5.0);
    q.w = w0;
  }
  if (!has_model_) {
    model_ = h;
    has_model_ = h.valid;
  }
  est_.state = TrackState::Tracking;
  est_.acquired = true;
  miss_s_ = lost_s_ = 0;
}

void ParticleTracker::search(const MotionMask& mask, const std::uint8_t* img, int stride, const Eigen::Matrix3d& H) noexcept {
  const auto blobs = mask.blobs();
  // The largest blob, grown by every blob overlapping its columns: a walker's legs, arms and head
  // are separate blobs one above the other.
  int seed = -1;
  for (std::size_t i = 0; i < blobs.size(); ++i)
    if (seed < 0 || blobs[i].area > blobs[static_cast<std::size_t>(seed)].area) seed = static_cast<int>(i);
  if (seed < 0) {
    candidate_frames_ = 0;
    return;
  }
  MotionBlob g = blobs[static_cast<std::size_t>(seed)];
  for (int pass = 0; pass < 2; ++pass)
    for (const MotionBlob& b : blobs) {
      const int margin = 6;
      if (b.x1 + margin < g.x0 || b.x0 - margin > g.x1) continue;
      g.x0 = std::min(g.x0, b.x0), g.x1 = std::max(g.x1, b.x1), g.y0 = std::min(g.y0, b.y0), g.y1 = std::max(g.y1, b.y1);
    }
  if (g.y1 - g.y0 + 1 < p_.min_blob_height_px || g.y1 - g.y0 < g.x1 - g.x0) {  // a person is upright
    candidate_frames_ = 0;
    return;
  }
  ImageWindow win;
  win.cx = 0.5F * static_cast<float>(g.x0 + g.x1);
  win.cy = 0.5F * static_cast<float>(g.y0 + g.y1);
  win.half_w = std::clamp(0.3F * static_cast<float>(g.x1 - g.x0 + 1), p_.min_half_px, p_.max_half_w_px);
  win.half_h = std::clamp(0.3F * static_cast<float>(g.y1 - g.y0 + 1), p_.min_half_px, p_.max_half_h_px);
  window_histogram(img, stride, w_, h_, win, p_.histogram_step, scratch_);
  if (has_model_ && bhattacharyya(model_, scratch_) < p_.acquire_similarity) {
    candidate_frames_ = 0;
    return;
  }
  if (candidate_frames_ > 0) {
    float px = candidate_.cx, py = candidate_.cy;
    transfer(H, px, py);
    candidate_frames_ = std::hypot(px - win.cx, py - win.cy) < p_.acquire_gate_px ? candidate_frames_ + 1 : 1;
  } else {
    candidate_frames_ = 1;
  }
  candidate_ = win;
  if (candidate_frames_ >= p_.acquire_frames) start_track(win, scratch_);
}

void ParticleTracker::predict(double dt, const Eigen::Matrix3d& H) noexcept {
  const bool lost = est_.state == TrackState::Lost;
  const double dv = p_.accel_std_pxps2 * dt, diff = lost ? p_.lost_diffusion_px : p_.diffusion_px;
  const auto damp = static_cast<float>(lost ? p_.velocity_damping_lost : 1.0);
  if (occluder_left_s_ > 0) {
    transfer(H, occluder_.cx, occluder_.cy);
    occluder_.cx += static_cast<float>(occ_vx_ * dt);
    occluder_.cy += static_cast<float>(occ_vy_ * dt);
    occluder_left_s_ -= dt;
  }
  if (has_anchor_) {
    transfer(H, anchor_.cx, anchor_.cy);
    anchor_.cx = std::clamp(anchor_.cx + static_cast<float>(anchor_vx_ * dt), 0.0F, static_cast<float>(w_ - 1));
    anchor_.cy = std::clamp(anchor_.cy + static_cast<float>(anchor_vy_ * dt), 0.0F, static_cast<float>(h_ - 1));
  }
  for (Particle& q : particles_) {
    transfer(H, q.x, q.y);  // where the background at the particle went
    q.vx = damp * q.vx + static_cast<float>(dv * rng_.normal());
    q.vy = damp * q.vy + static_cast<float>(dv * rng_.normal());
    q.x += static_cast<float>(q.vx * dt + diff * rng_.normal());
    q.y += static_cast<float>(q.vy * dt + 0.5 * diff * rng_.normal());
    q.x = std::clamp(q.x, 0.0F, static_cast<float>(w_ - 1));
    q.y = std::clamp(q.y, 0.0F, static_cast<float>(h_ - 1));
  }
}

void ParticleTracker::weigh(const MotionMask& mask, const std::uint8_t* img, int stride) noexcept {
  const float area = (2 * half_w_ + 1) * (2 * half_h_ + 1);
  double sum = 0;
  for (Particle& q : particles_) {
    const ImageWindow win{q.x, q.y, half_w_, half_h_};
    window_histogram(img, stride, w_, h_, win, p_.histogram_step, scratch_);
    const double bc = has_model_ ? bhattacharyya(model_, scratch_) : 0.5;
    const int moving = mask.count_in(static_cast<int>(q.x - half_w_), static_cast<int>(q.y - half_h_), static_cast<int>(q.x + half_w_),
                                     static_cast<int>(q.y + half_h_));
    double lik = std::exp(-p_.appearance_gain * (1.0 - bc)) * (p_.motion_floor + moving / area);
    if (occluder_left_s_ > 0 && std::abs(q.x - occluder_.cx) < occluder_.half_w && std::abs(q.y - occluder_.cy) < occluder_.half_h)
      lik *= p_.occluder_weight;
    q.w *= static_cast<float>(lik);
    sum += q.w;
  }
  const float n = static_cast<float>(particles_.size());
  if (!(sum > 1e-300)) {
    for (Particle& q : particles_) q.w = 1.0F / n;
    return;
  }
  for (Particle& q : particles_) q.w = static_cast<float>(q.w / sum);
}

void ParticleTracker::resample() noexcept {
  // Systematic resampling: one uniform offset, N evenly spaced pointers into the cumulative weights.
  const std::size_t n = particles_.size();
  double acc = 0;
  for (std::size_t i = 0; i < n; ++i) cumulative_[i] = (acc += particles_[i].w);
  const double step = acc / static_cast<double>(n);
  double u = rng_.uniform() * step;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i, u += step) {
    while (j + 1 < n && cumulative_[j] < u) ++j;
    spare_[i] = particles_[j];
    spare_[i].w = 1.0F / static_cast<float>(n);
  }
  particles_.swap(spare_);
}

void ParticleTracker::summarise(const MotionMask& mask, const std::uint8_t* img, int stride) noexcept {
  double mx = 0, my = 0, mvx = 0, mvy = 0, s2 = 0;
  const Particle* best = &particles_[0];
  for (const Particle& q : particles_) {
    mx += q.w * q.x, my += q.w * q.y, mvx += q.w * q.vx, mvy += q.w * q.vy;
    s2 += static_cast<double>(q.w) * q.w;
    if (q.w > best->w) best = &q;
  }
  double cxx = 0, cxy = 0, cyy = 0;
  for (const Particle& q : particles_) {
    cxx += q.w * (q.x - mx) * (q.x - mx), cxy += q.w * (q.x - mx) * (q.y - my), cyy += q.w * (q.y - my) * (q.y - my);
  }
  est_.ess = s2 > 0 ? 1.0 / s2 : 0.0;
  est_.cov_px2 << static_cast<float>(cxx), static_cast<float>(cxy), static_cast<float>(cxy), static_cast<float>(cyy);
  // While Lost the particles are spread wide and their mean can sit between two hypotheses: the
  // strongest particle is the estimate.
  const bool lost = est_.state == TrackState::Lost;
  est_.window = {lost ? best->x : static_cast<float>(mx), lost ? best->y : static_cast<float>(my), half_w_, half_h_};
  est_.vx_pxps = static_cast<float>(mvx);
  est_.vy_pxps = static_cast<float>(mvy);
  window_histogram(img, stride, w_, h_, est_.window, p_.histogram_step, scratch_);
  est_.confidence = bhattacharyya(model_, scratch_);
  const float area = (2 * half_w_ + 1) * (2 * half_h_ + 1);
  est_.moving_fraction = mask.count_in(static_cast<int>(est_.window.cx - half_w_), static_cast<int>(est_.window.cy - half_h_),
                                       static_cast<int>(est_.window.cx + half_w_), static_cast<int>(est_.window.cy + half_h_)) /
                         static_cast<double>(area);
}

const TrackEstimate& ParticleTracker::step(std::int64_t t_ns, const Eigen::Matrix3d& H, const MotionMask& mask, const std::uint8_t* img,
                                           int stride) noexcept {
  const double dt = last_t_ < 0 ? 0.08 : std::clamp(1e-9 * static_cast<double>(t_ns - last_t_), 1e-3, 1.0);
  last_t_ = t_ns;
  last_dt_ = dt;
  est_.timestamp_ns = t_ns;
  est_.acquired = false;
  if (est_.state == TrackState::Searching) {
    search(mask, img, stride, H);
    est_.unseen_s += dt;
    if (est_.state == TrackState::Searching) {
      est_.healthy = false;
      est_.confidence = 0;
      return est_;
    }
  } else {
    predict(dt, H);
  }
  weigh(mask, img, stride);
  summarise(mask, img, stride);
  if (est_.ess < p_.ess_fraction * static_cast<double>(particles_.size())) resample();

  const double need = est_.state == TrackState::Lost ? p_.reacquire_confidence : p_.track_confidence;
  // An estimate that has sat on someone else for lost_after_s is a miss whatever it looks like,
  // until a stereo check confirms it (confirm()).
  if (est_.confidence >= need && doubt_s_ < p_.lost_after_s) {
    est_.state = TrackState::Tracking;
    miss_s_ = lost_s_ = 0;
    est_.unseen_s = 0;
    if (p_.learn_in_step) learn(img, stride);
  } else {
    miss_s_ += dt;
    est_.unseen_s += dt;
    if (est_.state == TrackState::Tracking && miss_s_ >= p_.lost_after_s) est_.state = TrackState::Lost;
    if (est_.state == TrackState::Lost) {
      lost_s_ += dt;
      if (lost_s_ >= p_.give_up_s) {
        est_.state = TrackState::Searching;
        candidate_frames_ = 0;
        doubt_s_ = occluder_left_s_ = 0;
      }
    }
  }
  est_.healthy = est_.state == TrackState::Tracking && est_.confidence >= p_.track_confidence;
  return est_;
}

void ParticleTracker::learn(const std::uint8_t* img, int stride) noexcept {
  if (est_.state != TrackState::Tracking || est_.confidence < p_.learn_confidence) return;
  window_histogram(img, stride, w_, h_, est_.window, p_.histogram_step, scratch_);
  blend_histogram(model_, scratch_, p_.learning_rate);
}

void ParticleTracker::mark_occluder(const ImageWindow& occ, bool estimate_rejected) noexcept {
  if (est_.state == TrackState::Searching) return;
  if (occluder_left_s_ > 0) {
    // occluder_ is the last sighting carried to this frame: the residual is the occluder's own motion.
    const double idt = 1.0 / std::max(last_dt_, 1e-3);
    occ_vx_ += static_cast<float>(0.5 * (occ.cx - occluder_.cx) * idt);
    occ_vy_ += static_cast<float>(0.5 * (occ.cy - occluder_.cy) * idt);
  } else {
    occ_vx_ = occ_vy_ = 0;
  }
  occluder_ = occ;
  occluder_left_s_ = p_.occluder_hold_s;
  // The particles on the occluder lose their weight now (the next frame's weighing goes on doing
  // it); when the estimate was them, they are put back around the target's coasting position.
  double sum = 0;
  const float w0 = 1.0F / static_cast<float>(particles_.size());
  for (Particle& q : particles_) {
    if (std::abs(q.x - occ.cx) < occ.half_w && std::abs(q.y - occ.cy) < occ.half_h) {
      if (estimate_rejected && has_anchor_) {
        const float spread = 0.5F * half_w_ + static_cast<float>(20.0 * doubt_s_);
        q.x = std::clamp(anchor_.cx + static_cast<float>(rng_.normal()) * spread, 0.0F, static_cast<float>(w_ - 1));
        q.y = std::clamp(anchor_.cy + static_cast<float>(rng_.normal()) * 0.25F * half_h_, 0.0F, static_cast<float>(h_ - 1));
        q.vx = anchor_vx_ + static_cast<float>(rng_.normal() * 10.0);
        q.vy = anchor_vy_ + static_cast<float>(rng_.normal() * 5.0);
        q.w = w0 * static_cast<float>(p_.occluder_weight);
      } else {
        q.w *= static_cast<float>(p_.occluder_weight);
      }
    }
    sum += q.w;
  }
  if (sum > 1e-30) {
    for (Particle& q : particles_) q.w = static_cast<float>(q.w / sum);
    resample();
  }
  if (!estimate_rejected) return;
  doubt_s_ += last_dt_;
  miss_s_ = std::max(miss_s_, doubt_s_);
  est_.unseen_s += est_.unseen_s > 0 ? 0.0 : last_dt_;
  if (est_.state == TrackState::Tracking && doubt_s_ >= p_.lost_after_s) est_.state = TrackState::Lost;
  est_.healthy = false;
}

void ParticleTracker::confirm(const std::uint8_t* img, int stride, bool learn_now) noexcept {
  if (est_.state == TrackState::Searching) return;
  doubt_s_ = 0;
  if (est_.state == TrackState::Lost && est_.confidence >= p_.reacquire_confidence) {
    est_.state = TrackState::Tracking;
    miss_s_ = lost_s_ = 0;
    est_.unseen_s = 0;
  }
  est_.healthy = est_.state == TrackState::Tracking && est_.confidence >= p_.track_confidence;
  if (est_.healthy) {
    anchor_ = est_.window;
    anchor_vx_ = est_.vx_pxps;
    anchor_vy_ = est_.vy_pxps;
    has_anchor_ = true;
  }
  if (learn_now) learn(img, stride);
}

}  // namespace robot::moving_objects
