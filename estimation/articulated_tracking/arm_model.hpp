#pragma once
// The model of an articulated object that the tracker follows: a kinematic chain of revolute
// joints (axes, limits, fixed offsets), links carried by the joints (lengths, possibly unknown, and
// their appearance as textured boxes for the renderer), feature points in link frames, and the
// camera that watches it (pose and intrinsics). Plain data; the YAML form is read and written by
// app/track_arm, the simulator builds the same thing from its scenario.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "estimation/render/camera_model.hpp"
#include "estimation/render/procedural_texture.hpp"
#include "estimation/render/scene.hpp"

namespace robot::articulated {

inline constexpr int kMaxJoints = 6;
inline constexpr int kMaxLinks = 6;
inline constexpr int kMaxFeatures = 64;
inline constexpr int kMaxState = 2 * kMaxJoints + kMaxLinks;

// Joint j turns frame j about `axis` (unit, in frame j) by q_j. Frame j sits in frame j - 1 at
// `offset_m` plus the length of the link joint j - 1 carries along that frame's x axis (so a
// link's length moves every joint after it), turned by `fixed_rotation` before the joint's own
// rotation. Denavit-Hartenberg parameters map onto this (joint_from_dh).
struct JointModel {
  std::string name;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d fixed_rotation = Eigen::Matrix3d::Identity();
  double min_rad = -3.14159265358979, max_rad = 3.14159265358979;
};

// A link is a box along its joint's x axis from 0 to length_m (square cross-section width_m),
// with a housing box at its far end (the next joint, or the tool) centred at length_m. Texture
// offsets are part of the appearance: the pattern stays where it is on the real object whatever
// length the estimate gives the link.
struct LinkModel {
  int joint = 0;                 // the joint that carries the link
  double length_m = 0.3;
  bool length_known = true;      // false: the length is estimated (part of the state)
  double width_m = 0.06;
  double housing_length_m = 0.08, housing_width_m = 0.075;
  float albedo_scale = 1.0F, housing_albedo_scale = 0.7F;
  double texture_offset = 0, housing_texture_offset = 0;  // texels, as render::add_box lays them
};

// A feature point on a link surface: `along_m` from the link's start (or from its far end when
// from_end, e.g. on the housing), `lateral_m` its (y, z) in the link frame; `normal` the outward
// normal of the face it sits on (visibility needs the face to look at the camera).
struct FeatureModel {
  int link = 0;
  double along_m = 0;
  bool from_end = false;
  Eigen::Vector2d lateral_m = Eigen::Vector2d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();
};

struct ArmModel {
  std::string name = "arm";
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::vector<JointModel> joints;
  std::vector<LinkModel> links;
  std::vector<FeatureModel> features;
  render::ProceduralTextureParams texture;
  double texels_per_m = 900;
  render::CameraIntrinsics camera;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  // optical frame: z forward, x right, y down

  int joint_count() const { return static_cast<int>(joints.size()); }
  int link_count() const { return static_cast<int>(links.size()); }
  int feature_count() const { return static_cast<int>(features.size()); }
  // Empty if the model is usable, else what is wrong with it.
  std::string check() const;
};

// Standard Denavit-Hartenberg: link i is Rz(q_i + theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Joint i of
// this model then turns about z, sits at (a_{i-1}, 0, d_{i-1}) in frame i - 1 (a_{i-1} being the
// length of the link joint i - 1 carries, so it may be unknown) and is turned by
// Rx(alpha_{i-1}) Rz(theta_i). `prev_*` are link i - 1's parameters (zero for the first joint);
// the caller sets the carried link's length to prev_a_m.
JointModel joint_from_dh(double prev_d_m, double prev_alpha_rad, double theta_rad);

// Places features on every link: `per_face` points along each of the four long faces of the link
// box and two on each face of its housing (distal features, which make the length observable).
void add_default_features(ArmModel& m, int per_face);

// Appends the arm's boxes posed at joint angles q with link lengths `lengths` (one per link; the
// model's own when null). Object ids: id_base + id_stride * link (stride 0: one id for the arm).
void append_arm_rects(const ArmModel& m, const double* q, const double* lengths, int texture_index,
                      std::uint32_t id_base, std::uint32_t id_stride, std::vector<render::TexturedRect>& out);
// How many rectangles append_arm_rects adds.
inline std::size_t arm_rect_count(const ArmModel& m) { return 12 * m.links.size(); }

}  // namespace robot::articulated
