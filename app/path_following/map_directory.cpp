#include "app/path_following/map_directory.hpp"

#include <png.h>
#include <setjmp.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hal_sim/world/photo_loader.hpp"

namespace robot::app {

namespace fs = std::filesystem;
using path_following::KeyImageMap;

std::string write_grey_png(const std::string& path, const std::uint8_t* pixels, int width, int height) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return "cannot write " + path + ": " + std::strerror(errno);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return "libpng failed while writing " + path;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(pixels + static_cast<std::ptrdiff_t>(y) * width));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) return "cannot finish " + path + ": " + std::strerror(errno);
  return {};
}

namespace {

char name_buf[64];
std::string numbered(const char* stem, std::size_t i, const char* ext) {
  std::snprintf(name_buf, sizeof name_buf, "%s_%04zu.%s", stem, i, ext);
  return name_buf;
}

YAML::Node flow_seq() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

std::string check_map_directory_writable(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the map directory " + dir + ": " + ec.message();
  if (!fs::is_directory(dir, ec)) return dir + " is not a directory";
  const std::string probe = (fs::path(dir) / ".robotd-write-probe").string();
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) return "cannot write into the map directory " + dir + ": " + std::strerror(errno);
  const bool ok = std::fputc('x', f) != EOF;
  const bool closed = std::fclose(f) == 0;
  std::remove(probe.c_str());
  if (!ok || !closed) return "cannot write into the map directory " + dir + ": " + std::strerror(errno);
  return {};
}

std::string write_map_directory(const std::string& dir, KeyImageMap& map) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create the map directory " + dir + ": " + ec.message();
  YAML::Node root;
  root["version"] = map.version;
  YAML::Node cam;
  cam["width"] = map.camera.width;
  cam["height"] = map.camera.height;
  cam["fx"] = map.camera.fx;
  cam["fy"] = map.camera.fy;
  cam["cx"] = map.camera.cx;
  cam["cy"] = map.camera.cy;
  root["camera"] = cam;
  root["metres_per_unit"] = map.metres_per_unit;
  YAML::Node keys(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < map.keys.size(); ++i) {
    path_following::KeyImage& k = map.keys[i];
    k.image_file = numbered("key", i, "png");
    const std::string err = write_grey_png((fs::path(dir) / k.image_file).string(), k.grey.data(), map.camera.width, map.camera.height);
    if (!err.empty()) return err;
    YAML::Node n;
    n["image"] = k.image_file;
    n["frame_index"] = k.frame_index;
    n["timestamp_ns"] = k.timestamp_ns;
    n["odometry_distance_m"] = k.odometry_distance_m;
    YAML::Node R = flow_seq(), t = flow_seq();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R.push_back(k.R_prev(r, c));
    for (int r = 0; r < 3; ++r) t.push_back(k.t_prev(r));
    n["R_prev"] = R;
    n["t_prev"] = t;
    if (k.has_true_pose) {
      YAML::Node tp = flow_seq();
      tp.push_back(k.true_x_m);
      tp.push_back(k.true_y_m);
      tp.push_back(k.true_yaw_rad);
      n["true_pose"] = tp;
    }
    if (i < map.segments.size()) {
      path_following::Segment& s = map.segments[i];
      s.points_file = numbered("segment", i, "txt");
      const std::string p = (fs::path(dir) / s.points_file).string();
      std::FILE* f = std::fopen(p.c_str(), "w");
      if (!f) return "cannot write " + p + ": " + std::strerror(errno);
      std::fprintf(f, "# points of key images %zu and %zu: a_x a_y b_x b_y X Y Z (pixels; key image %zu's frame, map units)\n", i,
                   i + 1, i);
      for (const auto& q : s.points)
        std::fprintf(f, "%.3f %.3f %.3f %.3f %.6g %.6g %.6g\n", q.a.x(), q.a.y(), q.b.x(), q.b.y(), q.X.x(), q.X.y(), q.X.z());
      if (std::fclose(f) != 0) return "cannot finish " + p;
      n["points"] = s.points_file;
      n["point_count"] = s.points.size();
      n["reprojection_rms_px"] = s.reprojection_rms_px;
      if (s.rotation_only) n["rotation_only"] = true;
    }
    keys.push_back(n);
  }
  root["key_images"] = keys;
  if (!map.true_path.empty()) {
    const std::string pp = (fs::path(dir) / "true_path.txt").string();
    std::FILE* f = std::fopen(pp.c_str(), "w");
    if (!f) return "cannot write " + pp + ": " + std::strerror(errno);
    std::fprintf(f, "# the teach run's true path in the simulated world: x_m y_m (evaluation only)\n");
    for (const auto& q : map.true_path) std::fprintf(f, "%.4f %.4f\n", q.x(), q.y());
    if (std::fclose(f) != 0) return "cannot finish " + pp;
    root["true_path"] = "true_path.txt";
  }
  YAML::Emitter out;
  out << root;
  const std::string yp = (fs::path(dir) / "map.yaml").string();
  std::ofstream y(yp);
  y << "# Key-image map for visual teach and repeat (robot teach / robotd --teach)\n" << out.c_str() << "\n";
  if (!y) return "cannot write " + yp;
  // A map taught again into the same directory: the earlier map's key images and point files
  // beyond this one's count would stay behind (and count in the map's size).
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::size_t i = 0;
    char tail = 0;
    const bool key = std::sscanf(name.c_str(), "key_%zu.pn%c", &i, &tail) == 2 && tail == 'g' && i >= map.keys.size();
    const bool seg = std::sscanf(name.c_str(), "segment_%zu.tx%c", &i, &tail) == 2 && tail == 't' && i >= map.segments.size();
    if ((key || seg) && name == numbered(key ? "key" : "segment", i, key ? "png" : "txt")) fs::remove(e.path(), ec);
  }
  return {};
}

namespace {

template <typename T>
bool get(const YAML::Node& n, const char* key, T& v, const std::string& file, std::string& err) {
  const YAML::Node c = n[key];
  if (!c) {
    err = file + ":" + std::to_string(n.Mark().line + 1) + ": missing key '" + key + "'";
    return false;
  }
  try {
    v = c.as<T>();
  } catch (const YAML::Exception&) {
    err = file + ":" + std::to_string(c.Mark().line + 1) + ": key '" + key + "' has the wrong type";
    return false;
  }
  return true;
}

std::string read_points(const std::string& path, std::size_t expected, path_following::Segment& s) {
  std::ifstream in(path);
  if (!in) return path + ": cannot open the points file";
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double v[7];
    for (double& x : v)
      if (!(is >> x) || !std::isfinite(x)) return path + ":" + std::to_string(ln) + ": expected 7 numbers (a_x a_y b_x b_y X Y Z)";
    path_following::SegmentPoint p;
    p.a = {static_cast<float>(v[0]), static_cast<float>(v[1])};
    p.b = {static_cast<float>(v[2]), static_cast<float>(v[3])};
    p.X = {static_cast<float>(v[4]), static_cast<float>(v[5]), static_cast<float>(v[6])};
    s.points.push_back(p);
  }
  if (s.points.size() != expected)
    return path + ": " + std::to_string(s.points.size()) + " points, map.yaml says " + std::to_string(expected) + " (truncated?)";
  return {};
}

}  // namespace

std::string read_map_directory(const std::string& dir, KeyImageMap& map) {
  map = {};
  const std::string yp = (fs::path(dir) / "map.yaml").string();
  if (!fs::is_directory(dir)) return dir + ": no such map directory";
  if (!fs::exists(yp)) return yp + ": missing (not a map directory?)";
  YAML::Node root;
  try {
    root = YAML::LoadFile(yp);
  } catch (const YAML::Exception& e) {
    return yp + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg;
  }
  std::string err;
  if (!root.IsMap()) return yp + ": not a YAML mapping";
  if (!get(root, "version", map.version, yp, err)) return err;
  if (map.version != 1) return yp + ": version " + std::to_string(map.version) + " (this build reads version 1)";
  const YAML::Node cam = root["camera"];
  if (!cam || !cam.IsMap()) return yp + ": missing the camera section";
  if (!get(cam, "width", map.camera.width, yp, err) || !get(cam, "height", map.camera.height, yp, err) ||
      !get(cam, "fx", map.camera.fx, yp, err) || !get(cam, "fy", map.camera.fy, yp, err) || !get(cam, "cx", map.camera.cx, yp, err) ||
      !get(cam, "cy", map.camera.cy, yp, err))
    return err;
  if (!map.camera.valid() || map.camera.width > 8192 || map.camera.height > 8192) return yp + ": camera: implausible size or focal length";
  if (!get(root, "metres_per_unit", map.metres_per_unit, yp, err)) return err;
  const YAML::Node keys = root["key_images"];
  if (!keys || !keys.IsSequence() || keys.size() < 2) return yp + ": key_images must list at least two key images";
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const YAML::Node n = keys[i];
    path_following::KeyImage k;
    std::vector<double> R, t;
    if (!get(n, "image", k.image_file, yp, err) || !get(n, "frame_index", k.frame_index, yp, err) ||
        !get(n, "timestamp_ns", k.timestamp_ns, yp, err) || !get(n, "R_prev", R, yp, err) || !get(n, "t_prev", t, yp, err))
      return err;
    if (n["odometry_distance_m"]) get(n, "odometry_distance_m", k.odometry_distance_m, yp, err);
    if (n["true_pose"]) {
      std::vector<double> tp;
      if (!get(n, "true_pose", tp, yp, err)) return err;
      if (tp.size() != 3) return yp + ":" + std::to_string(n.Mark().line + 1) + ": true_pose needs 3 numbers (x_m, y_m, yaw_rad)";
      k.has_true_pose = true;
      k.true_x_m = tp[0];
      k.true_y_m = tp[1];
      k.true_yaw_rad = tp[2];
    }
    if (R.size() != 9 || t.size() != 3) return yp + ":" + std::to_string(n.Mark().line + 1) + ": R_prev needs 9 numbers, t_prev 3";
    for (int r = 0; r < 3; ++r) {
      k.t_prev(r) = t[static_cast<std::size_t>(r)];
      for (int c = 0; c < 3; ++c) k.R_prev(r, c) = R[static_cast<std::size_t>(r * 3 + c)];
    }
    if (!k.R_prev.allFinite() || !k.t_prev.allFinite() || std::abs(k.R_prev.determinant() - 1) > 1e-3)
      return yp + ":" + std::to_string(n.Mark().line + 1) + ": R_prev is not a rotation";
    const std::string ip = (fs::path(dir) / k.image_file).string();
    sim::GreyImage img;
    const std::string ierr = sim::load_grey_image(ip, img);
    if (!ierr.empty()) return ip + ": " + ierr;
    if (img.width != map.camera.width || img.height != map.camera.height)
      return ip + ": " + std::to_string(img.width) + " x " + std::to_string(img.height) + ", the camera is " +
             std::to_string(map.camera.width) + " x " + std::to_string(map.camera.height);
    k.grey = std::move(img.pixels);
    map.keys.push_back(std::move(k));
    if (i + 1 < keys.size()) {
      path_following::Segment s;
      std::size_t count = 0;
      if (!get(n, "points", s.points_file, yp, err) || !get(n, "point_count", count, yp, err)) return err;
      if (n["reprojection_rms_px"]) get(n, "reprojection_rms_px", s.reprojection_rms_px, yp, err);
      if (n["rotation_only"]) get(n, "rotation_only", s.rotation_only, yp, err);
      const std::string perr = read_points((fs::path(dir) / s.points_file).string(), count, s);
      if (!perr.empty()) return perr;
      map.segments.push_back(std::move(s));
    }
  }
  if (root["true_path"]) {
    std::string file;
    if (!get(root, "true_path", file, yp, err)) return err;
    const std::string pp = (fs::path(dir) / file).string();
    std::ifstream in(pp);
    if (!in) return pp + ": cannot open the true path";
    std::string line;
    int ln = 0;
    while (std::getline(in, line)) {
      ++ln;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream is(line);
      double x = 0, y = 0;
      if (!(is >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) return pp + ":" + std::to_string(ln) + ": expected x_m y_m";
      map.true_path.emplace_back(x, y);
    }
  }
  return {};
}

std::uint64_t map_directory_bytes(const std::string& dir) {
  std::uint64_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

}  // namespace robot::app
