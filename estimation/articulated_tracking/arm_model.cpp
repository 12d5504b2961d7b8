#include "estimation/articulated_tracking/arm_model.hpp"

#include <algorithm>
#include <cmath>

namespace robot::articulated {

std::string ArmModel::check() const {
  if (joints.empty()) return "no joints";
  if (joint_count() > kMaxJoints) return "more than " + std::to_string(kMaxJoints) + " joints";
  if (link_count() > kMaxLinks) return "more than " + std::to_string(kMaxLinks) + " links";
  if (feature_count() > kMaxFeatures) return "more than " + std::to_string(kMaxFeatures) + " features";
  if (features.empty()) return "no features";
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (std::abs(joints[j].axis.norm() - 1.0) > 1e-6) return "joint " + std::to_string(j) + ": axis is not a unit vector";
    if (!(joints[j].min_rad < joints[j].max_rad)) return "joint " + std::to_string(j) + ": min_deg must be below max_deg";
  }
  std::vector<int> carried(joints.size(), 0);
  for (std::size_t l = 0; l < links.size(); ++l) {
    const LinkModel& k = links[l];
    if (k.joint < 0 || k.joint >= joint_count()) return "link " + std::to_string(l) + ": no joint " + std::to_string(k.joint);
    if (++carried[static_cast<std::size_t>(k.joint)] > 1) return "joint " + std::to_string(k.joint) + " carries two links";
    if (!(k.length_m > 0) || !(k.width_m > 0)) return "link " + std::to_string(l) + ": length and width must be positive";
  }
  for (std::size_t f = 0; f < features.size(); ++f)
    if (features[f].link < 0 || features[f].link >= link_count()) return "feature " + std::to_string(f) + ": no link " + std::to_string(features[f].link);
  if (camera.width < 16 || camera.height < 16 || !(camera.fx > 0) || !(camera.fy > 0)) return "camera intrinsics are not valid";
  return {};
}

JointModel joint_from_dh(double prev_d_m, double prev_alpha_rad, double theta_rad) {
  JointModel j;
  j.axis = Eigen::Vector3d::UnitZ();
  j.offset_m = Eigen::Vector3d(0, 0, prev_d_m);  // a_{i-1} is the carried link's length, along x
  j.fixed_rotation = (Eigen::AngleAxisd(prev_alpha_rad, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  return j;
}

void add_default_features(ArmModel& m, int per_face) {
  // The four long faces of a link box, as (lateral direction, outward normal) in the link frame.
  const Eigen::Vector2d dirs[4] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int l = 0; l < m.link_count(); ++l) {
    const LinkModel& k = m.links[static_cast<std::size_t>(l)];
    // Clear of the housing at the link's start (the previous link's) and the one at its end.
    const double a0 = 0.5 * k.housing_length_m + 0.03, a1 = k.length_m - 0.5 * k.housing_length_m - 0.03;
    for (const Eigen::Vector2d& d : dirs) {
      for (int i = 0; i < per_face; ++i) {
        FeatureModel f;
        f.link = l;
        f.along_m = per_face == 1 ? 0.5 * (a0 + a1) : a0 + (a1 - a0) * i / (per_face - 1);
        f.lateral_m = 0.5 * k.width_m * d;
        f.normal = Eigen::Vector3d(0, d.x(), d.y());
        m.features.push_back(f);
      }
      FeatureModel h;  // on the housing, measured from the link's end: it moves with the length
      h.link = l;
      h.along_m = 0;
      h.from_end = true;
      h.lateral_m = 0.5 * k.housing_width_m * d;
      h.normal = Eigen::Vector3d(0, d.x(), d.y());
      m.features.push_back(h);
    }
  }
}

namespace {
// render::add_box lays each face's texture from an offset it derives from the box centre; shift
// the faces so the pattern starts at `offset` whatever centre the box was given.
void add_box_at_offset(std::vector<render::TexturedRect>& out, const Eigen::Vector3d& c, const Eigen::Vector3d& size,
                       int tex, double tpm, std::uint32_t id, float albedo, double offset, const Eigen::Isometry3d& T) {
  const std::size_t first = out.size();
  render::add_box(out, c, size, 0.0, tex, tpm, id, albedo);
  const double delta = offset - out[first].texture_offset_u;
  for (std::size_t k = first; k < out.size(); ++k) {
    out[k].texture_offset_u += delta;
    out[k].texture_offset_v += 0.37 * delta;
    out[k] = render::transformed(out[k], T);
  }
}
}  // namespace

void append_arm_rects(const ArmModel& m, const double* q, const double* lengths, int texture_index, std::uint32_t id_base,
                      std::uint32_t id_stride, std::vector<render::TexturedRect>& out) {
  // Forward kinematics as in ArmKinematics, inline: this runs in the simulator too.
  Eigen::Isometry3d T = m.T_world_base;
  double carried_length = 0;  // length of the link the previous joint carries
  for (int j = 0; j < m.joint_count(); ++j) {
    const JointModel& jm = m.joints[static_cast<std::size_t>(j)];
    T.translation() += T.linear() * (jm.offset_m + Eigen::Vector3d(carried_length, 0, 0));
    T.linear() = T.linear() * jm.fixed_rotation * Eigen::AngleAxisd(q[j], jm.axis).toRotationMatrix();
    carried_length = 0;
    for (int l = 0; l < m.link_count(); ++l) {
      const LinkModel& k = m.links[static_cast<std::size_t>(l)];
      if (k.joint != j) continue;
      const double L = lengths ? lengths[l] : k.length_m;
      carried_length = L;
      const auto id = id_base + id_stride * static_cast<std::uint32_t>(l);
      add_box_at_offset(out, {0.5 * L, 0, 0}, {L, k.width_m, k.width_m}, texture_index, m.texels_per_m, id, k.albedo_scale,
                        k.texture_offset, T);
      add_box_at_offset(out, {L, 0, 0}, {k.housing_length_m, k.housing_width_m, k.housing_width_m}, texture_index,
                        m.texels_per_m, id, k.housing_albedo_scale, k.housing_texture_offset, T);
    }
  }
}

}  // namespace robot::articulated
