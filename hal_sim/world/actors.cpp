#include "hal_sim/world/actors.hpp"

#include <algorithm>
#include <cmath>

#include "hal_sim/world/arm_models.hpp"
#include "hal_sim/world/world_builder.hpp"

namespace robot::sim {

Actors::Actors(const WorldSpec& spec) : spec_(spec), waits_(std::make_unique<PersonWaits>(spec.people.size())) {
  for (const auto& p : spec.people) {
    person_tex_.push_back(texture_index(spec, p.texture));
    person_tpm_.push_back(spec.textures[static_cast<std::size_t>(person_tex_.back())].texels_per_m);
  }
  for (std::size_t i = 0; i < spec.arms.size(); ++i) {
    arm_tex_.push_back(texture_index(spec, spec.arms[i].texture));
    arm_tpm_.push_back(spec.textures[static_cast<std::size_t>(arm_tex_.back())].texels_per_m);
    arm_models_.push_back(arm_model_of(spec, i));
  }
  for (const auto& m : spec.movers) {
    mover_tex_.push_back(texture_index(spec, m.texture));
    mover_tpm_.push_back(spec.textures[static_cast<std::size_t>(mover_tex_.back())].texels_per_m);
  }
}

PersonState Actors::person(std::size_t i, double t_s) const {
  PersonState st = scripted(i, t_s - waits_->waited_s(i, t_s));
  if (waits_->waiting(i, t_s)) {
    st.vx_mps = st.vy_mps = 0;
    st.walking = false;
    st.waiting = true;
  }
  return st;
}

PersonState Actors::scripted(std::size_t i, double t_s) const {
  const PersonSpec& p = spec_.people[i];
  PersonState st;
  st.script_s = t_s;
  if (p.path.empty()) return st;
  st.x_m = p.path[0][0];
  st.y_m = p.path[0][1];
  if (p.path.size() > 1) st.yaw_rad = std::atan2(p.path[1][1] - p.path[0][1], p.path[1][0] - p.path[0][0]);
  // Walk the legs (travel, then the pause at the leg's end), looping if asked.
  double total = 0;
  for (std::size_t k = 0; k + 1 < p.path.size(); ++k)
    total += std::hypot(p.path[k + 1][0] - p.path[k][0], p.path[k + 1][1] - p.path[k][1]) / p.speed_mps + p.path[k + 1][2];
  double t = std::max(0.0, t_s - p.start_s - p.path[0][2]);
  if (t_s - p.start_s < p.path[0][2]) return st;  // waiting at the start
  if (p.loop && total > 0) t = std::fmod(t, total);
  for (std::size_t k = 0; k + 1 < p.path.size(); ++k) {
    const double dx = p.path[k + 1][0] - p.path[k][0], dy = p.path[k + 1][1] - p.path[k][1];
    const double len = std::hypot(dx, dy), walk = len / p.speed_mps;
    st.yaw_rad = std::atan2(dy, dx);
    if (t < walk) {
      const double f = t / walk;
      st.x_m = p.path[k][0] + f * dx;
      st.y_m = p.path[k][1] + f * dy;
      st.vx_mps = p.speed_mps * dx / len;
      st.vy_mps = p.speed_mps * dy / len;
      st.walking = true;
      return st;
    }
    t -= walk;
    st.x_m = p.path[k + 1][0];
    st.y_m = p.path[k + 1][1];
    if (t < p.path[k + 1][2]) return st;
    t -= p.path[k + 1][2];
  }
  return st;
}

ArmState Actors::arm(std::size_t i, double t_s) const {
  const ArmSpec& a = spec_.arms[i];
  ArmState st;
  st.joints = static_cast<int>(std::min<std::size_t>(a.joints.size(), st.joint_rad.size()));
  for (int j = 0; j < st.joints; ++j) {
    const ArmJointSpec& js = a.joints[static_cast<std::size_t>(j)];
    st.joint_rad[static_cast<std::size_t>(j)] = js.offset_rad + js.amplitude_rad * std::sin(2 * M_PI * t_s / js.period_s + js.phase_rad);
  }
  return st;
}

std::array<double, 2> Actors::mover(std::size_t i, double t_s) const {
  const MoverSpec& m = spec_.movers[i];
  const double len = std::hypot(m.to_m[0] - m.from_m[0], m.to_m[1] - m.from_m[1]);
  const double leg = len / m.speed_mps, cycle = 2 * (leg + m.pause_s);
  double t = std::max(0.0, t_s - m.start_s);
  t = std::fmod(t, cycle);
  double f;
  if (t < leg) f = t / leg;
  else if (t < leg + m.pause_s) f = 1;
  else if (t < 2 * leg + m.pause_s) f = 1 - (t - leg - m.pause_s) / leg;
  else f = 0;
  return {m.from_m[0] + f * (m.to_m[0] - m.from_m[0]), m.from_m[1] + f * (m.to_m[1] - m.from_m[1])};
}

std::size_t Actors::max_rects() const {
  std::size_t arm_rects = 0;
  for (const auto& m : arm_models_) arm_rects += articulated::arm_rect_count(m);
  return 6 * (spec_.people.size() * 6 + spec_.movers.size()) + arm_rects;
}

void Actors::rects_at(double t_s, std::vector<render::TexturedRect>& out) const {
  for (std::size_t i = 0; i < spec_.people.size(); ++i) {
    const PersonSpec& p = spec_.people[i];
    const PersonState s = person(i, t_s);
    const double h = p.height_m;
    const Eigen::Vector3d fwd(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0), left(-fwd.y(), fwd.x(), 0);
    const Eigen::Vector3d base(s.x_m, s.y_m, 0);
    // Legs swing while walking (a stride every ~1.1 s), which gives frame differencing something to see;
    // on script time, so a person who waited picks up the stride where they left it.
    const double swing = s.walking ? 0.18 * h * 0.45 * std::sin(2 * M_PI * s.script_s / 1.1) : 0.0;
    const auto id = kPersonIdBase + static_cast<std::uint32_t>(i);
    const int tex = person_tex_[i];
    const double tpm = person_tpm_[i];
    const double leg_h = 0.47 * h, torso_h = 0.33 * h, head = 0.13 * h;
    render::add_box(out, base + 0.1 * left + swing * fwd + Eigen::Vector3d(0, 0, 0.5 * leg_h), {0.14, 0.13, leg_h}, s.yaw_rad, tex, tpm, id, 0.7F);
    render::add_box(out, base - 0.1 * left - swing * fwd + Eigen::Vector3d(0, 0, 0.5 * leg_h), {0.14, 0.13, leg_h}, s.yaw_rad, tex, tpm, id, 0.7F);
    render::add_box(out, base + Eigen::Vector3d(0, 0, leg_h + 0.5 * torso_h), {0.24, 0.42, torso_h}, s.yaw_rad, tex, tpm, id, 1.0F);
    render::add_box(out, base + 0.26 * left - swing * fwd + Eigen::Vector3d(0, 0, leg_h + 0.55 * torso_h), {0.1, 0.09, 0.9 * torso_h}, s.yaw_rad, tex, tpm, id, 0.85F);
    render::add_box(out, base - 0.26 * left + swing * fwd + Eigen::Vector3d(0, 0, leg_h + 0.55 * torso_h), {0.1, 0.09, 0.9 * torso_h}, s.yaw_rad, tex, tpm, id, 0.85F);
    render::add_box(out, base + Eigen::Vector3d(0, 0, leg_h + torso_h + 0.03 + 0.5 * head), {0.19, 0.16, head}, s.yaw_rad, tex, tpm, id, 1.25F);
  }
  for (std::size_t i = 0; i < spec_.arms.size(); ++i) {
    // The tracker's model draws the same boxes: a link from joint to joint and a housing at its end.
    const ArmState s = arm(i, t_s);
    articulated::append_arm_rects(arm_models_[i], s.joint_rad.data(), nullptr, arm_tex_[i], kArmIdBase + static_cast<std::uint32_t>(i),
                                  0, out);
  }
  for (std::size_t i = 0; i < spec_.movers.size(); ++i) {
    const MoverSpec& m = spec_.movers[i];
    const auto xy = mover(i, t_s);
    const double yaw = std::atan2(m.to_m[1] - m.from_m[1], m.to_m[0] - m.from_m[0]);
    render::add_box(out, {xy[0], xy[1], 0.5 * m.size_m[2]}, {m.size_m[0], m.size_m[1], m.size_m[2]}, yaw, mover_tex_[i],
                    mover_tpm_[i], kMoverIdBase + static_cast<std::uint32_t>(i));
  }
}

}  // namespace robot::sim
