#include "app/config/world_config.hpp"

#include <cmath>
#include <set>

namespace robot::app {

namespace {
constexpr double kBig = 1e5;
constexpr double kDeg = M_PI / 180.0;

std::array<double, 2> xy(ConfigMap& m, const std::string& key) {
  const auto v = m.numbers(key, 2, {}, -kBig, kBig);
  if (v.empty()) m.fail(key, "required key is missing (a list of 2 numbers)");
  return {v[0], v[1]};
}
std::array<double, 3> xyz(ConfigMap& m, const std::string& key, const std::vector<double>& def = {}) {
  const auto v = m.numbers(key, 3, def, -kBig, kBig);
  if (v.empty()) m.fail(key, "required key is missing (a list of 3 numbers)");
  return {v[0], v[1], v[2]};
}

void read_texture(ConfigMap m, const std::string& name, sim::TextureSpec& t) {
  t.name = name;
  t.texels_per_m = m.number("texels_per_m", t.texels_per_m, 1, 1e5);
  t.image = m.string("image", "");
  ConfigMap p = m.map("procedural");
  auto& pp = t.procedural;
  pp.size_px = static_cast<int>(p.integer("size_px", pp.size_px, 16, 4096));
  pp.seed = static_cast<std::uint64_t>(p.integer("seed", static_cast<std::int64_t>(pp.seed), 0, 1LL << 62));
  pp.octaves = static_cast<int>(p.integer("octaves", pp.octaves, 1, 12));
  pp.base_period_px = p.number("base_period_px", pp.base_period_px, 2, 4096);
  pp.persistence = p.number("persistence", pp.persistence, 0.05, 1.0);
  pp.mean = p.number("mean", pp.mean, 0, 1);
  pp.contrast = p.number("contrast", pp.contrast, 0, 1);
  pp.speckles = static_cast<int>(p.integer("speckles", pp.speckles, 0, 1000000));
  pp.speckle_radius_px = p.number("speckle_radius_px", pp.speckle_radius_px, 0.5, 100);
  pp.stripes = static_cast<int>(p.integer("stripes", pp.stripes, 0, 10000));
  p.finish();
  if (!t.image.empty() && m.has("procedural")) m.fail("image", "give either image or procedural, not both");
  m.finish();
}

sim::Mount read_mount_fields(ConfigMap& m, sim::Mount mount) {
  const auto p = m.numbers("position_m", 3, {mount.x_m, mount.y_m, mount.z_m}, -100, 100);
  mount.x_m = p[0];
  mount.y_m = p[1];
  mount.z_m = p[2];
  const auto r = m.numbers("rpy_deg", 3, {mount.roll_rad / kDeg, mount.pitch_rad / kDeg, mount.yaw_rad / kDeg}, -360, 360);
  mount.roll_rad = r[0] * kDeg;
  mount.pitch_rad = r[1] * kDeg;
  mount.yaw_rad = r[2] * kDeg;
  return mount;
}

void read_camera(ConfigMap m, sim::CameraSpec& c, SensorRole role, SensorDrivers* drivers) {
  c.enabled = m.boolean("enabled", c.enabled);
  c.width = static_cast<int>(m.integer("width_px", c.width, 8, 8192));
  c.height = static_cast<int>(m.integer("height_px", c.height, 8, 8192));
  c.hfov_rad = m.number("hfov_deg", c.hfov_rad / kDeg, 5, 170) * kDeg;
  c.rate_hz = m.number("rate_hz", c.rate_hz, 0.1, 500);
  c.noise_std = m.number("noise_std", c.noise_std, 0, 50);
  c.exposure_s = m.number("exposure_s", c.exposure_s, 1e-5, 1);
  c.motion_blur_samples = static_cast<int>(m.integer("motion_blur_samples", c.motion_blur_samples, 1, 32));
  c.vibration_deg = m.number("vibration_deg", c.vibration_deg, 0, 10);
  c.vibration_full_speed_mps = m.number("vibration_full_speed_mps", c.vibration_full_speed_mps, 0.01, 10);
  c.pitch_per_accel_deg_per_mps2 = m.number("pitch_per_accel_deg_per_mps2", c.pitch_per_accel_deg_per_mps2, 0, 10);
  const auto d = m.numbers("distortion_k1_k2_p1_p2_k3", 5, {c.k1, c.k2, c.p1, c.p2, c.k3}, -5, 5);
  c.k1 = d[0]; c.k2 = d[1]; c.p1 = d[2]; c.p2 = d[3]; c.k3 = d[4];
  c.mount = read_mount_fields(m, c.mount);
  if (drivers) {
    const render::CameraIntrinsics k = c.intrinsics();
    read_sensor_driver(m, role, {c.width, c.height, c.rate_hz, k.fx, k.fy, k.cx, k.cy, 0},
                       role == SensorRole::Mono ? drivers->mono : drivers->forward);
  }
  m.finish();
}
// `boxes:` of `m`, appended to the world's; their textures must be among `names`.
void read_boxes(ConfigMap& m, const std::set<std::string>& names, sim::WorldSpec& w) {
  for (ConfigMap& e : m.maps("boxes", 10000)) {
    sim::BoxSpec s;
    // A box of no or negative size would be drawn inside out and never touched: refused.
    const auto size = e.numbers("size_m", 3, {}, 0.001, kBig);
    if (size.empty()) e.fail("size_m", "required key is missing (a list of 3 numbers)");
    s.size_m = {size[0], size[1], size[2]};
    const auto c = e.numbers("centre_m", 2, {}, -kBig, kBig);
    if (c.empty()) e.fail("centre_m", "required key is missing ([x, y]; boxes stand on the floor)");
    s.centre_m = {c[0], c[1], 0.5 * s.size_m[2]};
    s.yaw_rad = e.number("yaw_deg", 0, -360, 360) * kDeg;
    s.texture = e.required_string("texture");
    if (!names.count(s.texture)) e.fail("texture", "texture '" + s.texture + "' is not defined under world.textures");
    e.finish();
    w.boxes.push_back(s);
  }
}
}  // namespace

void read_world(ConfigMap m, sim::WorldSpec& w) {
  {
    ConfigMap tm = m.map("textures");
    // Texture names are the keys; every entry is a texture.
    if (m.has("textures")) {
      for (const std::string& name : tm.keys()) {
        sim::TextureSpec t;
        read_texture(tm.map(name), name, t);
        w.textures.push_back(t);
      }
    }
    tm.finish();
  }
  std::set<std::string> names;
  for (const auto& t : w.textures) names.insert(t.name);
  auto tex = [&](ConfigMap& mm, const std::string& key, bool required) {
    const std::string v = required ? mm.required_string(key) : mm.string(key, "");
    if (!v.empty() && !names.count(v)) mm.fail(key, "texture '" + v + "' is not defined under world.textures");
    return v;
  };
  {
    ConfigMap f = m.map("floor");
    w.floor_texture = tex(f, "texture", m.has("floor"));
    if (m.has("floor")) {
      w.floor_min_m = xy(f, "min_m");
      w.floor_max_m = xy(f, "max_m");
    }
    f.finish();
  }
  {
    ConfigMap c = m.map("ceiling");
    w.ceiling_texture = tex(c, "texture", m.has("ceiling"));
    w.ceiling_height_m = c.number("height_m", w.ceiling_height_m, 1, 50);
    c.finish();
  }
  w.background_albedo = static_cast<float>(m.number("background_albedo", w.background_albedo, 0, 1));
  for (ConfigMap& e : m.maps("walls", 10000)) {
    sim::WallSpec s;
    s.from_m = xy(e, "from_m");
    s.to_m = xy(e, "to_m");
    s.height_m = e.number("height_m", s.height_m, 0.01, 100);
    s.texture = tex(e, "texture", true);
    e.finish();
    w.walls.push_back(s);
  }
  read_boxes(m, names, w);
  for (ConfigMap& e : m.maps("posters", 10000)) {
    sim::PosterSpec s;
    s.centre_m = xyz(e, "centre_m");
    s.size_m = xy(e, "size_m");
    s.facing_yaw_rad = e.number("facing_deg", 0, -360, 360) * kDeg;
    s.texture = tex(e, "texture", true);
    e.finish();
    w.posters.push_back(s);
  }
  for (ConfigMap& e : m.maps("stairs", 100)) {
    sim::StairsSpec s;
    s.start_m = xy(e, "start_m");
    s.direction_yaw_rad = e.number("direction_deg", 0, -360, 360) * kDeg;
    s.steps = static_cast<int>(e.integer("steps", s.steps, 1, 100));
    s.rise_m = e.number("rise_m", s.rise_m, 0.01, 1);
    s.run_m = e.number("run_m", s.run_m, 0.05, 2);
    s.width_m = e.number("width_m", s.width_m, 0.1, 20);
    s.texture = tex(e, "texture", true);
    e.finish();
    w.stairs.push_back(s);
  }
  for (ConfigMap& e : m.maps("people", 100)) {
    sim::PersonSpec s;
    s.texture = tex(e, "texture", true);
    s.height_m = e.number("height_m", s.height_m, 0.5, 2.5);
    s.speed_mps = e.number("speed_mps", s.speed_mps, 0.05, 5);
    s.start_s = e.number("start_s", s.start_s, 0, kBig);
    s.loop = e.boolean("loop", s.loop);
    // People wait for a robot in their way (hal_sim/world/pedestrian_yielding.hpp); a gap beyond
    // 3 m is not personal space, it would stop people across a room.
    s.yields_to_robot = e.boolean("yields_to_robot", s.yields_to_robot);
    s.personal_space_m = e.number("personal_space_m", s.personal_space_m, 0, 3);
    const auto pts = e.points("path_m", true, -kBig, kBig, 1000);
    // Optional pause at each path point (s), as many as there are points.
    const std::vector<double> pauses = e.numbers("pauses_s", pts.size(), std::vector<double>(pts.size(), 0.0), 0, kBig);
    for (std::size_t k = 0; k < pts.size(); ++k) s.path.push_back({pts[k][0], pts[k][1], pauses[k]});
    e.finish();
    w.people.push_back(s);
  }
  for (ConfigMap& e : m.maps("arms", 20)) {
    sim::ArmSpec s;
    s.base_m = xyz(e, "base_m");
    s.base_yaw_rad = e.number("base_yaw_deg", 0, -360, 360) * kDeg;
    s.link_width_m = e.number("link_width_m", s.link_width_m, 0.005, 1);
    s.texture = tex(e, "texture", true);
    s.link_lengths_m = e.number_list("link_lengths_m", 1, 7, 0.01, 5);
    for (ConfigMap& j : e.maps("joints", 8)) {
      sim::ArmJointSpec js;
      js.offset_rad = j.number("offset_deg", 0, -360, 360) * kDeg;
      js.amplitude_rad = j.number("amplitude_deg", 30, 0, 360) * kDeg;
      js.period_s = j.number("period_s", 6, 0.1, 1000);
      js.phase_rad = j.number("phase_deg", 0, -360, 360) * kDeg;
      j.finish();
      s.joints.push_back(js);
    }
    if (s.joints.size() != s.link_lengths_m.size() + 1)
      e.fail("joints", "needs one joint more than links (joint 0 is the base yaw)");
    e.finish();
    w.arms.push_back(s);
  }
  for (ConfigMap& e : m.maps("movers", 100)) {
    sim::MoverSpec s;
    s.from_m = xy(e, "from_m");
    s.to_m = xy(e, "to_m");
    s.size_m = xyz(e, "size_m", {s.size_m[0], s.size_m[1], s.size_m[2]});
    s.speed_mps = e.number("speed_mps", s.speed_mps, 0.05, 50);
    s.start_s = e.number("start_s", s.start_s, 0, kBig);
    s.pause_s = e.number("pause_s", s.pause_s, 0, kBig);
    s.texture = tex(e, "texture", true);
    e.finish();
    w.movers.push_back(s);
  }
  read_lighting(m, w.lighting);
  m.finish();
}

void read_lighting(ConfigMap& m, std::vector<sim::LightKey>& keys) {
  keys.clear();
  for (ConfigMap& e : m.maps("lighting", 1000)) {
    sim::LightKey k;
    k.at_s = e.required_number("at_s", 0, kBig);
    k.gain = e.number("gain", 1.0, 0, 10);
    k.offset = e.number("offset", 0.0, -255, 255);
    e.finish();
    if (!keys.empty() && k.at_s < keys.back().at_s) e.fail("at_s", "lighting keys must be in time order");
    keys.push_back(k);
  }
}

void read_sensors(ConfigMap m, sim::SensorSpecs& s, SensorDrivers* drivers) {
  if (m.has("mono_camera")) read_camera(m.map("mono_camera"), s.mono, SensorRole::Mono, drivers);
  else m.map("mono_camera").finish();
  if (m.has("forward_camera")) read_camera(m.map("forward_camera"), s.forward, SensorRole::Forward, drivers);
  else m.map("forward_camera").finish();
  {
    ConfigMap c = m.map("stereo");
    auto& st = s.stereo;
    st.enabled = c.boolean("enabled", st.enabled);
    st.width = static_cast<int>(c.integer("width_px", st.width, 8, 8192));
    st.height = static_cast<int>(c.integer("height_px", st.height, 8, 8192));
    st.hfov_rad = c.number("hfov_deg", st.hfov_rad / kDeg, 5, 170) * kDeg;
    st.rate_hz = c.number("rate_hz", st.rate_hz, 0.1, 500);
    st.baseline_m = c.number("baseline_m", st.baseline_m, 0.01, 2);
    st.noise_std = c.number("noise_std", st.noise_std, 0, 50);
    st.mount = read_mount_fields(c, st.mount);
    if (drivers) {
      const render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(st.width, st.height, st.hfov_rad);
      read_sensor_driver(c, SensorRole::Stereo, {st.width, st.height, st.rate_hz, k.fx, k.fy, k.cx, k.cy, 0}, drivers->stereo);
    }
    c.finish();
  }
  {
    ConfigMap c = m.map("tof");
    auto& t = s.tof;
    t.enabled = c.boolean("enabled", t.enabled);
    t.width = static_cast<int>(c.integer("width_px", t.width, 8, 4096));
    t.height = static_cast<int>(c.integer("height_px", t.height, 8, 4096));
    t.hfov_rad = c.number("hfov_deg", t.hfov_rad / kDeg, 5, 170) * kDeg;
    t.vfov_rad = c.number("vfov_deg", t.vfov_rad / kDeg, 5, 170) * kDeg;
    t.rate_hz = c.number("rate_hz", t.rate_hz, 0.1, 500);
    t.modulation_hz = c.number("modulation_hz", t.modulation_hz, 1e5, 1e9);
    t.amplitude_at_1m = c.number("amplitude_at_1m", t.amplitude_at_1m, 1, 65535);
    t.min_amplitude = c.number("min_amplitude", t.min_amplitude, 0, 65535);
    t.depth_noise_m = c.number("depth_noise_m", t.depth_noise_m, 0, 1);
    t.mount = read_mount_fields(c, t.mount);
    if (drivers) {
      const render::CameraIntrinsics k = t.intrinsics();
      read_sensor_driver(c, SensorRole::Tof, {t.width, t.height, t.rate_hz, k.fx, k.fy, k.cx, k.cy, t.modulation_hz}, drivers->tof);
    }
    std::vector<ConfigMap> eps = c.maps("episodes", 1000);
    if (c.has("episodes")) t.episodes.clear();
    for (ConfigMap& e : eps) {
      sim::TofEpisode ep;
      ep.at_s = e.required_number("at_s", 0, kBig);
      ep.duration_s = e.required_number("duration_s", 0, kBig);
      ep.kind = e.string("kind", ep.kind, {"multipath", "flying_pixels", "blackout"});
      ep.strength = e.number("strength", ep.strength, 0, 10);
      e.finish();
      t.episodes.push_back(ep);
    }
    c.finish();
  }
  {
    ConfigMap c = m.map("imu");
    auto& i = s.imu;
    i.enabled = c.boolean("enabled", i.enabled);
    i.rate_hz = c.number("rate_hz", i.rate_hz, 1, 2000);
    i.gyro_noise_density = c.number("gyro_noise_density_radps_per_sqrt_hz", i.gyro_noise_density, 0, 1);
    i.gyro_bias_walk = c.number("gyro_bias_walk_radps_per_sqrt_s", i.gyro_bias_walk, 0, 1);
    i.gyro_bias_initial = c.number("gyro_bias_initial_radps", i.gyro_bias_initial, 0, 1);
    i.accel_noise_density = c.number("accel_noise_density_mps2_per_sqrt_hz", i.accel_noise_density, 0, 10);
    i.accel_bias_walk = c.number("accel_bias_walk_mps2_per_sqrt_s", i.accel_bias_walk, 0, 10);
    i.gyro_range_radps = c.number("gyro_range_radps", i.gyro_range_radps, 0.1, 100);
    i.accel_range_mps2 = c.number("accel_range_mps2", i.accel_range_mps2, 1, 1000);
    i.mount = read_mount_fields(c, i.mount);
    c.finish();
  }
  m.finish();
}

void read_world_additions(ConfigMap m, sim::WorldSpec& w) {
  std::set<std::string> names;
  for (const auto& t : w.textures) names.insert(t.name);
  read_boxes(m, names, w);
  m.finish();
}

}  // namespace robot::app
