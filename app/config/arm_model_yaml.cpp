#include "app/config/arm_model_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "app/config/config_map.hpp"

namespace robot::app {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string vec(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}
std::string vec3(const Eigen::Vector3d& v) { return vec(v.data(), 3); }

std::string pose_yaml(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const double xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
  return "{position_m: " + vec3(T.translation()) + ", orientation_xyzw: " + vec(xyzw, 4) + "}";
}

Eigen::Isometry3d read_pose(ConfigMap m) {
  const auto p = m.numbers("position_m", 3, {0, 0, 0}, -1e4, 1e4);
  const auto q = m.numbers("orientation_xyzw", 4, {0, 0, 0, 1}, -1, 1);
  m.finish();
  Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (std::abs(quat.norm() - 1.0) > 1e-6) m.fail("orientation_xyzw", "is not a unit quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

Eigen::Vector3d v3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
}  // namespace

std::string arm_model_to_yaml(const articulated::ArmModel& m) {
  std::string y = "# Articulated arm model (robot track-arm): a chain of revolute joints, links as textured boxes,\n"
                  "# feature points in link frames, and the camera that watches it.\n";
  y += "name: " + m.name + "\n";
  y += "base: " + pose_yaml(m.T_world_base) + "\n";
  y += "joints:\n";
  for (const auto& j : m.joints) {
    const Eigen::Quaterniond q(j.fixed_rotation);
    const double xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
    y += "  - {name: " + j.name + ", axis: " + vec3(j.axis) + ", offset_m: " + vec3(j.offset_m) + ", fixed_rotation_xyzw: " + vec(xyzw, 4) +
         ", min_deg: " + num(j.min_rad / kDeg) + ", max_deg: " + num(j.max_rad / kDeg) + "}\n";
  }
  y += "links:\n";
  for (const auto& l : m.links)
    y += "  - {joint: " + std::to_string(l.joint) + ", length_m: " + num(l.length_m) + ", length_known: " + (l.length_known ? "true" : "false") +
         ", width_m: " + num(l.width_m) + ", housing_length_m: " + num(l.housing_length_m) + ", housing_width_m: " + num(l.housing_width_m) +
         ", albedo_scale: " + num(l.albedo_scale) + ", housing_albedo_scale: " + num(l.housing_albedo_scale) +
         ", texture_offset: " + num(l.texture_offset) + ", housing_texture_offset: " + num(l.housing_texture_offset) + "}\n";
  y += "features:\n";
  for (const auto& f : m.features)
    y += "  - {link: " + std::to_string(f.link) + ", along_m: " + num(f.along_m) + ", from_end: " + (f.from_end ? "true" : "false") +
         ", lateral_m: " + vec(f.lateral_m.data(), 2) + ", normal: " + vec3(f.normal) + "}\n";
  const auto& t = m.texture;
  y += "appearance:\n  texels_per_m: " + num(m.texels_per_m) + "\n";
  y += "  texture: {size_px: " + std::to_string(t.size_px) + ", seed: " + std::to_string(t.seed) + ", octaves: " + std::to_string(t.octaves) +
       ", base_period_px: " + num(t.base_period_px) + ", persistence: " + num(t.persistence) + ", mean: " + num(t.mean) +
       ", contrast: " + num(t.contrast) + ", speckles: " + std::to_string(t.speckles) + ", speckle_radius_px: " + num(t.speckle_radius_px) +
       ", stripes: " + std::to_string(t.stripes) + "}\n";
  const auto& k = m.camera;
  const double d[5] = {k.k1, k.k2, k.p1, k.p2, k.k3};
  y += "camera:\n  width_px: " + std::to_string(k.width) + "\n  height_px: " + std::to_string(k.height) + "\n  fx: " + num(k.fx) +
       "\n  fy: " + num(k.fy) + "\n  cx: " + num(k.cx) + "\n  cy: " + num(k.cy) + "\n  distortion_k1_k2_p1_p2_k3: " + vec(d, 5) +
       "\n  pose: " + pose_yaml(m.T_world_cam) + "\n";
  return y;
}

namespace {
articulated::ArmModel arm_model_from_node(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap()) throw ConfigError(source, 0, 0, "", "an arm model is a YAML mapping");
  ConfigMap m(root, source, "");
  articulated::ArmModel a;
  a.name = m.string("name", "arm");
  a.T_world_base = read_pose(m.map("base", true));
  // A joint is given by axis, offset and fixed rotation, or by its Denavit-Hartenberg parameters
  // (dh: {a_m, d_m, alpha_deg, theta_deg}: its own link's, standard convention).
  struct Dh {
    bool given = false;
    double a = 0, d = 0, alpha = 0, theta = 0;
  };
  std::vector<Dh> dh;
  std::vector<ConfigMap> joint_maps = m.maps("joints", articulated::kMaxJoints);
  for (ConfigMap& j : joint_maps) {
    articulated::JointModel jm;
    jm.name = j.string("name", "joint" + std::to_string(a.joints.size()));
    Dh h;
    if (j.has("dh")) {
      ConfigMap dm = j.map("dh");
      h.given = true;
      h.a = dm.number("a_m", 0, -100, 100);
      h.d = dm.number("d_m", 0, -100, 100);
      h.alpha = dm.number("alpha_deg", 0, -360, 360) * kDeg;
      h.theta = dm.number("theta_deg", 0, -360, 360) * kDeg;
      dm.finish();
      if (j.has("axis") || j.has("offset_m") || j.has("fixed_rotation_xyzw")) j.fail("dh", "give dh or axis/offset_m/fixed_rotation_xyzw, not both");
    } else {
      const Eigen::Vector3d axis = v3(j.numbers("axis", 3, {0, 0, 1}, -1, 1));
      if (axis.norm() < 1e-6) j.fail("axis", "must not be zero");
      jm.axis = axis.normalized();
      jm.offset_m = v3(j.numbers("offset_m", 3, {0, 0, 0}, -100, 100));
      const auto q = j.numbers("fixed_rotation_xyzw", 4, {0, 0, 0, 1}, -1, 1);
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (std::abs(quat.norm() - 1.0) > 1e-6) j.fail("fixed_rotation_xyzw", "is not a unit quaternion");
      jm.fixed_rotation = quat.normalized().toRotationMatrix();
    }
    jm.min_rad = j.number("min_deg", -180, -360, 360) * kDeg;
    jm.max_rad = j.number("max_deg", 180, -360, 360) * kDeg;
    if (!(jm.min_rad < jm.max_rad)) j.fail("max_deg", "must be above min_deg");
    j.finish();
    a.joints.push_back(jm);
    dh.push_back(h);
  }
  if (a.joints.empty()) m.fail("joints", "at least one joint");
  for (ConfigMap& l : m.maps("links", articulated::kMaxLinks)) {
    articulated::LinkModel lk;
    lk.joint = static_cast<int>(l.integer("joint", 0, 0, static_cast<std::int64_t>(a.joints.size()) - 1));
    lk.length_m = l.required_number("length_m", 0.005, 100);
    lk.length_known = l.boolean("length_known", true);
    lk.width_m = l.number("width_m", lk.width_m, 0.001, 10);
    lk.housing_length_m = l.number("housing_length_m", lk.housing_length_m, 0.0, 10);
    lk.housing_width_m = l.number("housing_width_m", lk.housing_width_m, 0.0, 10);
    lk.albedo_scale = static_cast<float>(l.number("albedo_scale", lk.albedo_scale, 0, 10));
    lk.housing_albedo_scale = static_cast<float>(l.number("housing_albedo_scale", lk.housing_albedo_scale, 0, 10));
    lk.texture_offset = l.number("texture_offset", 0, -1e9, 1e9);
    lk.housing_texture_offset = l.number("housing_texture_offset", 0, -1e9, 1e9);
    l.finish();
    a.links.push_back(lk);
  }
  // DH joints: each sits where the previous joint's DH parameters put it; the previous joint's a_m
  // is the length of the link it carries (or an offset along its x when it carries none).
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    if (!dh[i].given) continue;
    const Dh prev = i > 0 && dh[i - 1].given ? dh[i - 1] : Dh{};
    const articulated::JointModel made = articulated::joint_from_dh(prev.d, prev.alpha, dh[i].theta);
    a.joints[i].axis = made.axis;
    a.joints[i].offset_m = made.offset_m;
    a.joints[i].fixed_rotation = made.fixed_rotation;
    if (i == 0 || !prev.given) continue;
    bool carried = false;
    for (const auto& l : a.links)
      if (l.joint == static_cast<int>(i) - 1) {
        carried = true;
        if (std::abs(l.length_m - prev.a) > 1e-9)
          joint_maps[i - 1].fail("dh", "a_m must equal the length_m of the link this joint carries");
      }
    if (!carried) a.joints[i].offset_m.x() += prev.a;
  }
  for (ConfigMap& f : m.maps("features", articulated::kMaxFeatures)) {
    articulated::FeatureModel fm;
    fm.link = static_cast<int>(f.integer("link", 0, 0, std::max<std::int64_t>(0, static_cast<std::int64_t>(a.links.size()) - 1)));
    fm.along_m = f.number("along_m", 0, -100, 100);
    fm.from_end = f.boolean("from_end", false);
    const auto lat = f.numbers("lateral_m", 2, {0, 0}, -10, 10);
    fm.lateral_m = {lat[0], lat[1]};
    const Eigen::Vector3d n = v3(f.numbers("normal", 3, {0, 1, 0}, -1, 1));
    if (n.norm() < 1e-6) f.fail("normal", "must not be zero");
    fm.normal = n.normalized();
    f.finish();
    a.features.push_back(fm);
  }
  {
    ConfigMap ap = m.map("appearance", true);
    a.texels_per_m = ap.number("texels_per_m", a.texels_per_m, 1, 1e6);
    ConfigMap t = ap.map("texture", true);
    auto& p = a.texture;
    p.size_px = static_cast<int>(t.integer("size_px", p.size_px, 16, 4096));
    p.seed = static_cast<std::uint64_t>(t.integer("seed", static_cast<std::int64_t>(p.seed), 0, std::int64_t{1} << 62));
    p.octaves = static_cast<int>(t.integer("octaves", p.octaves, 1, 12));
    p.base_period_px = t.number("base_period_px", p.base_period_px, 2, 4096);
    p.persistence = t.number("persistence", p.persistence, 0, 1);
    p.mean = t.number("mean", p.mean, 0, 1);
    p.contrast = t.number("contrast", p.contrast, 0, 1);
    p.speckles = static_cast<int>(t.integer("speckles", p.speckles, 0, 1000000));
    p.speckle_radius_px = t.number("speckle_radius_px", p.speckle_radius_px, 0, 100);
    p.stripes = static_cast<int>(t.integer("stripes", p.stripes, 0, 10000));
    t.finish();
    ap.finish();
  }
  {
    ConfigMap c = m.map("camera", true);
    auto& k = a.camera;
    k.width = static_cast<int>(c.integer("width_px", k.width, 16, 8192));
    k.height = static_cast<int>(c.integer("height_px", k.height, 16, 8192));
    k.fx = c.required_number("fx", 1, 1e6);
    k.fy = c.required_number("fy", 1, 1e6);
    k.cx = c.required_number("cx", -1e5, 1e5);
    k.cy = c.required_number("cy", -1e5, 1e5);
    const auto d = c.numbers("distortion_k1_k2_p1_p2_k3", 5, {0, 0, 0, 0, 0}, -5, 5);
    k.k1 = d[0];
    k.k2 = d[1];
    k.p1 = d[2];
    k.p2 = d[3];
    k.k3 = d[4];
    a.T_world_cam = read_pose(c.map("pose", true));
    c.finish();
  }
  m.finish();
  if (const std::string err = a.check(); !err.empty()) throw ConfigError(source, 0, 0, "", err);
  return a;
}
}  // namespace

articulated::ArmModel arm_model_from_yaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.line + 1, e.mark.column + 1, "", "not YAML: " + e.msg);
  }
  return arm_model_from_node(root, source);
}

articulated::ArmModel load_arm_model(const std::string& file) {
  return arm_model_from_node(load_yaml_file(file), file);  // size limit, one document, a mapping
}

}  // namespace robot::app
