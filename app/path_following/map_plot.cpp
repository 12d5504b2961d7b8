#include "app/path_following/map_plot.hpp"

#include <vector>

#include "app/report/canvas.hpp"
#include "app/report/plot_frame.hpp"

namespace robot::app {

std::string plot_map(const path_following::KeyImageMap& map, const std::string& png_path) {
  std::vector<Eigen::Vector3d> c, ahead;
  double step = 0;
  for (std::size_t k = 1; k < map.keys.size(); ++k) step += map.keys[k].t_prev.norm();
  step = map.keys.size() > 1 ? 0.5 * step / static_cast<double>(map.keys.size() - 1) : 1;
  PlotFrame f;
  for (std::size_t k = 0; k < map.keys.size(); ++k) {
    const Eigen::Isometry3d T = map.pose_in_first(static_cast<int>(k));
    c.push_back(T.translation());
    ahead.push_back(T * Eigen::Vector3d(0, 0, step));
    f.grow(c.back().x(), c.back().z());
    f.grow(ahead.back().x(), ahead.back().z());
  }
  Canvas canvas(900, 700);
  f.draw_axes(canvas, "key images from above (x right, z forward; map units)", 0.5 * step + 1e-3);
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (k > 0) canvas.line(f.px(c[k - 1].x()), f.py(c[k - 1].z()), f.px(c[k].x()), f.py(c[k].z()), {120, 120, 120});
    canvas.line(f.px(c[k].x()), f.py(c[k].z()), f.px(ahead[k].x()), f.py(ahead[k].z()), {220, 60, 40}, 2);
    canvas.dot(f.px(c[k].x()), f.py(c[k].z()), 3, {30, 60, 200});
    if (c.size() < 60 || k % 5 == 0)
      canvas.text(static_cast<int>(f.px(c[k].x())) + 5, static_cast<int>(f.py(c[k].z())) - 4,
                  std::to_string(map.keys[k].frame_index), {0, 0, 0});
  }
  std::string err;
  if (!write_png(png_path, canvas, &err)) return err;
  return {};
}

}  // namespace robot::app
