#include "estimation/path_following/image_pyramid.hpp"

#include <algorithm>
#include <stdexcept>

namespace robot::path_following {

void ImagePyramid::configure(int width, int height, int levels) {
  if (width < 8 || height < 8) throw std::invalid_argument("ImagePyramid: image smaller than 8 x 8");
  levels_ = std::clamp(levels, 1, kMaxLevels);
  image_.assign(static_cast<std::size_t>(levels_), {});
  gx_ = gy_ = image_;
  int w = width, h = height;
  for (int l = 0; l < levels_; ++l) {
    if (w < 8 || h < 8) {  // no level smaller than a patch's core
      levels_ = l;
      break;
    }
    image_[static_cast<std::size_t>(l)].resize(w, h);
    gx_[static_cast<std::size_t>(l)].resize(w, h);
    gy_[static_cast<std::size_t>(l)].resize(w, h);
    w = (w + 1) / 2;
    h = (h + 1) / 2;
  }
  image_.resize(static_cast<std::size_t>(levels_));
  gx_.resize(static_cast<std::size_t>(levels_));
  gy_.resize(static_cast<std::size_t>(levels_));
  tmp_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0F);
}

void ImagePyramid::build(const std::uint8_t* grey, int stride) noexcept {
  vision::ImageF32& l0 = image_[0];
  for (int y = 0; y < l0.height; ++y) {
    const std::uint8_t* src = grey + static_cast<std::ptrdiff_t>(y) * stride;
    float* dst = l0.row(y);
    for (int x = 0; x < l0.width; ++x) dst[x] = static_cast<float>(src[x]);
  }
  gradients(0);
  for (int l = 1; l < levels_; ++l) {
    const vision::ImageF32& s = image_[static_cast<std::size_t>(l - 1)];
    vision::ImageF32& d = image_[static_cast<std::size_t>(l)];
    // Horizontal [1 2 1] / 4 at the even columns, then vertical at the even rows.
    for (int y = 0; y < s.height; ++y) {
      const float* r = s.row(y);
      float* t = tmp_.data() + static_cast<std::ptrdiff_t>(y) * d.width;
      for (int x = 0; x < d.width; ++x) {
        const int xc = 2 * x, xl = std::max(xc - 1, 0), xr = std::min(xc + 1, s.width - 1);
        t[x] = 0.25F * (r[xl] + 2 * r[xc] + r[xr]);
      }
    }
    for (int y = 0; y < d.height; ++y) {
      const int yc = 2 * y, yu = std::max(yc - 1, 0), yd = std::min(yc + 1, s.height - 1);
      const float* tu = tmp_.data() + static_cast<std::ptrdiff_t>(yu) * d.width;
      const float* tc = tmp_.data() + static_cast<std::ptrdiff_t>(yc) * d.width;
      const float* td = tmp_.data() + static_cast<std::ptrdiff_t>(yd) * d.width;
      float* o = d.row(y);
      for (int x = 0; x < d.width; ++x) o[x] = 0.25F * (tu[x] + 2 * tc[x] + td[x]);
    }
    gradients(l);
  }
}

void ImagePyramid::gradients(int level) noexcept {
  const vision::ImageF32& im = image_[static_cast<std::size_t>(level)];
  vision::ImageF32& gx = gx_[static_cast<std::size_t>(level)];
  vision::ImageF32& gy = gy_[static_cast<std::size_t>(level)];
  const int w = im.width, h = im.height;
  for (int y = 0; y < h; ++y) {
    const float* r = im.row(y);
    const float* ru = im.row(std::max(y - 1, 0));
    const float* rd = im.row(std::min(y + 1, h - 1));
    float* ox = gx.row(y);
    float* oy = gy.row(y);
    for (int x = 0; x < w; ++x) {
      const int xl = std::max(x - 1, 0), xr = std::min(x + 1, w - 1);
      ox[x] = (r[xr] - r[xl]) / static_cast<float>(xr - xl);
      oy[x] = (rd[x] - ru[x]) / static_cast<float>((y + 1 < h ? y + 1 : y) - (y > 0 ? y - 1 : y));
    }
  }
}

}  // namespace robot::path_following
