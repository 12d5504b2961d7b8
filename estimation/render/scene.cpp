#include "estimation/render/scene.hpp"

#include <cmath>

namespace robot::render {

void add_box(std::vector<TexturedRect>& out, const Eigen::Vector3d& c, const Eigen::Vector3d& s, double yaw,
             int texture, double texels_per_m, std::uint32_t object_id, float albedo_scale) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ex = R.col(0), ey = R.col(1), ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d h = 0.5 * s;
  auto face = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double su, double sv,
                  double offset) {
    TexturedRect r;
    r.origin = o;
    r.axis_u = u;
    r.axis_v = v;
    r.size_u_m = su;
    r.size_v_m = sv;
    r.texture = texture;
    r.texels_per_m = texels_per_m;
    r.texture_offset_u = offset;
    r.texture_offset_v = 0.37 * offset;
    r.object_id = object_id;
    r.albedo_scale = albedo_scale;
    out.push_back(r);
  };
  const double off = std::fmod(std::abs(c.x() * 13.1 + c.y() * 7.7), 50.0) * texels_per_m;
  face(c - h.x() * ex - h.y() * ey - h.z() * ez, ex, ez, s.x(), s.z(), off);             // -y side
  face(c - h.x() * ex + h.y() * ey - h.z() * ez, ex, ez, s.x(), s.z(), off + 11);        // +y side
  face(c - h.x() * ex - h.y() * ey - h.z() * ez, ey, ez, s.y(), s.z(), off + 23);        // -x side
  face(c + h.x() * ex - h.y() * ey - h.z() * ez, ey, ez, s.y(), s.z(), off + 37);        // +x side
  face(c - h.x() * ex - h.y() * ey + h.z() * ez, ex, ey, s.x(), s.y(), off + 53);        // top
  face(c - h.x() * ex - h.y() * ey - h.z() * ez, ex, ey, s.x(), s.y(), off + 71);        // bottom
}

TexturedRect make_wall(double x0, double y0, double x1, double y1, double z0, double z1, int texture,
                       double texels_per_m) {
  TexturedRect r;
  const Eigen::Vector3d a(x0, y0, z0), b(x1, y1, z0);
  r.origin = a;
  r.size_u_m = (b - a).norm();
  r.axis_u = (b - a) / r.size_u_m;
  r.axis_v = Eigen::Vector3d::UnitZ();
  r.size_v_m = z1 - z0;
  r.texture = texture;
  r.texels_per_m = texels_per_m;
  r.texture_offset_u = std::fmod(std::abs(x0 * 3.3 + y0 * 5.1), 20.0) * texels_per_m;
  return r;
}

TexturedRect make_floor(double x0, double y0, double x1, double y1, double z, int texture, double texels_per_m) {
  TexturedRect r;
  r.origin = Eigen::Vector3d(x0, y0, z);
  r.size_u_m = x1 - x0;
  r.size_v_m = y1 - y0;
  r.texture = texture;
  r.texels_per_m = texels_per_m;
  return r;
}

TexturedRect transformed(const TexturedRect& r, const Eigen::Isometry3d& T) {
  TexturedRect o = r;
  o.origin = T * r.origin;
  o.axis_u = T.linear() * r.axis_u;
  o.axis_v = T.linear() * r.axis_v;
  return o;
}

}  // namespace robot::render
