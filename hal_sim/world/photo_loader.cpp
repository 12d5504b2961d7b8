#include "hal_sim/world/photo_loader.hpp"

#include <png.h>
#include <setjmp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace robot::sim {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

std::string load_png(std::FILE* f, GreyImage& out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "out of memory";
  }
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {  // libpng reports errors by longjmp
    png_destroy_read_struct(&png, &info, nullptr);
    return "corrupt PNG";
  }
  png_init_io(png, f);
  png_read_info(png, info);
  const png_byte colour = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (colour & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (colour == PNG_COLOR_TYPE_RGB || colour == PNG_COLOR_TYPE_RGB_ALPHA || colour == PNG_COLOR_TYPE_PALETTE)
    png_set_rgb_to_gray(png, 1, 0.299, 0.587);  // the BT.601 weights OpenCV uses: the same textures as before
  png_read_update_info(png, info);
  const auto w = static_cast<int>(png_get_image_width(png, info)), h = static_cast<int>(png_get_image_height(png, info));
  if (png_get_channels(png, info) != 1 || w <= 0 || h <= 0 || w > 32768 || h > 32768) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "unsupported PNG layout";
  }
  out.width = w;
  out.height = h;
  out.pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  rows.resize(static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) rows[static_cast<std::size_t>(y)] = out.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
  png_read_image(png, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  return {};
}

struct JpegError {
  jpeg_error_mgr mgr;
  jmp_buf jump;
};
extern "C" void jpeg_fail(j_common_ptr c) { longjmp(reinterpret_cast<JpegError*>(c->err)->jump, 1); }

std::string load_jpeg(std::FILE* f, GreyImage& out) {
  jpeg_decompress_struct cinfo{};
  JpegError err{};
  cinfo.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = jpeg_fail;
  if (setjmp(err.jump)) {
    jpeg_destroy_decompress(&cinfo);
    return "corrupt JPEG";
  }
  jpeg_create_decompress(&cinfo);
  jpeg_stdio_src(&cinfo, f);
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&cinfo);
  const auto w = static_cast<int>(cinfo.output_width), h = static_cast<int>(cinfo.output_height);
  if (cinfo.output_components != 1 || w <= 0 || h <= 0 || w > 32768 || h > 32768) {
    jpeg_destroy_decompress(&cinfo);
    return "unsupported JPEG layout";
  }
  out.width = w;
  out.height = h;
  out.pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = out.pixels.data() + static_cast<std::size_t>(cinfo.output_scanline) * static_cast<std::size_t>(w);
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return {};
}
}  // namespace

std::string load_grey_image(const std::string& path, GreyImage& out) {
  out = GreyImage{};
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return std::string("cannot open: ") + std::strerror(errno);
  unsigned char sig[8] = {};
  const std::size_t n = std::fread(sig, 1, sizeof sig, f.get());
  std::rewind(f.get());
  if (n == 8 && png_sig_cmp(sig, 0, 8) == 0) return load_png(f.get(), out);
  if (n >= 3 && sig[0] == 0xFF && sig[1] == 0xD8 && sig[2] == 0xFF) return load_jpeg(f.get(), out);
  return "not a PNG or JPEG file";
}

GreyImage shrink_by_area(const GreyImage& in, double scale) {
  GreyImage out;
  out.width = std::max(1, static_cast<int>(in.width * scale));
  out.height = std::max(1, static_cast<int>(in.height * scale));
  out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  const double sx = static_cast<double>(in.width) / out.width, sy = static_cast<double>(in.height) / out.height;
  for (int oy = 0; oy < out.height; ++oy) {
    const double y0 = oy * sy, y1 = y0 + sy;
    for (int ox = 0; ox < out.width; ++ox) {
      const double x0 = ox * sx, x1 = x0 + sx;
      double sum = 0, area = 0;
      for (int y = static_cast<int>(y0); y < std::min(in.height, static_cast<int>(std::ceil(y1))); ++y) {
        const double wy = std::min(y1, y + 1.0) - std::max(y0, static_cast<double>(y));
        for (int x = static_cast<int>(x0); x < std::min(in.width, static_cast<int>(std::ceil(x1))); ++x) {
          const double w = wy * (std::min(x1, x + 1.0) - std::max(x0, static_cast<double>(x)));
          sum += w * in.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(x)];
          area += w;
        }
      }
      out.pixels[static_cast<std::size_t>(oy) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(ox)] =
          static_cast<std::uint8_t>(std::lround(area > 0 ? sum / area : 0.0));
    }
  }
  return out;
}

}  // namespace robot::sim
