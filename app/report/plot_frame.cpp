#include "app/report/plot_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace robot::app {

namespace {
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kInk{30, 30, 30};
}  // namespace

void PlotFrame::grow(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  if (!any_) {
    xmin_ = xmax_ = x;
    ymin_ = ymax_ = y;
    any_ = true;
    return;
  }
  xmin_ = std::min(xmin_, x);
  xmax_ = std::max(xmax_, x);
  ymin_ = std::min(ymin_, y);
  ymax_ = std::max(ymax_, y);
}

void PlotFrame::draw_axes(Canvas& c, const std::string& title, double pad_m) {
  xmin_ -= pad_m;
  xmax_ += pad_m;
  ymin_ -= pad_m;
  ymax_ += pad_m;
  height_ = c.height();
  scale_ = std::min((c.width() - left_ - right_) / (xmax_ - xmin_), (c.height() - top_ - bottom_) / (ymax_ - ymin_));
  char label[64];
  for (double gx = std::ceil(xmin_); gx <= xmax_; gx += 1.0) {
    c.line(px(gx), py(ymin_), px(gx), py(ymax_), kGrid);
    std::snprintf(label, sizeof label, "%.0f", std::abs(gx) < 1e-9 ? 0.0 : gx);
    c.text(static_cast<int>(px(gx)) - 3, static_cast<int>(py(ymin_)) + 6, label, kInk);
  }
  for (double gy = std::ceil(ymin_); gy <= ymax_; gy += 1.0) {
    c.line(px(xmin_), py(gy), px(xmax_), py(gy), kGrid);
    std::snprintf(label, sizeof label, "%.0f", std::abs(gy) < 1e-9 ? 0.0 : gy);
    c.text(static_cast<int>(px(xmin_)) - 8 - Canvas::text_width(label), static_cast<int>(py(gy)) - 3, label, kInk);
  }
  c.text(c.width() / 2 - 20, c.height() - 25, "x [m]", kInk);
  c.text(8, top_ - 20, "y [m]", kInk);
  c.text(left_, 12, title, kInk, 2);
}

}  // namespace robot::app
