#pragma once
// A top-down metric plot (REP-103: x right, y up) on a Canvas: bounds grown from the points it
// must show, a common scale on both axes, a 1 m grid with labels, a title.
#include <string>

#include "app/report/canvas.hpp"

namespace robot::app {

class PlotFrame {
 public:
  void grow(double x, double y);
  // Fixes the mapping (with `pad_m` around the points) and draws grid, axis labels and title.
  void draw_axes(Canvas& c, const std::string& title, double pad_m = 0.5);
  double px(double x) const { return left_ + (x - xmin_) * scale_; }
  double py(double y) const { return height_ - bottom_ - (y - ymin_) * scale_; }
  double pixels_per_m() const { return scale_; }

 private:
  bool any_ = false;
  double xmin_ = 0, xmax_ = 0, ymin_ = 0, ymax_ = 0;
  double scale_ = 1;
  int left_ = 60, right_ = 20, top_ = 50, bottom_ = 60, height_ = 0;
};

}  // namespace robot::app
