#include "app/report/canvas.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>

#include "tests/support/run_process.hpp"

using robot::app::Canvas;
using robot::app::Rgb;

TEST(Canvas, DrawsLinesAndTextInsideTheImage) {
  Canvas c(50, 40);
  c.line(0, 0, 49, 39, {255, 0, 0}, 1);
  EXPECT_EQ(c.get(0, 0).r, 255);
  EXPECT_EQ(c.get(49, 39).r, 255);
  EXPECT_EQ(c.get(49, 0).g, 255);  // untouched background
  c.text(2, 2, "8", {0, 0, 0});
  int dark = 0;
  for (int y = 2; y < 10; ++y)
    for (int x = 2; x < 8; ++x) dark += c.get(x, y).r == 0;
  EXPECT_GT(dark, 10);
  c.line(-100, -100, 1000, 1000, {0, 0, 255});  // clipped, never out of bounds
}

TEST(Canvas, WritesAPngLibpngReadsBack) {
  Canvas c(17, 9, {10, 20, 30});
  c.set(3, 4, {200, 100, 50});
  const std::string path = robot::test::make_temp_dir("png") + "/t.png";
  std::string err;
  ASSERT_TRUE(robot::app::write_png(path, c, &err)) << err;
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&img, path.c_str()));
  img.format = PNG_FORMAT_RGB;
  std::vector<unsigned char> px(PNG_IMAGE_SIZE(img));
  ASSERT_TRUE(png_image_finish_read(&img, nullptr, px.data(), 0, nullptr));
  EXPECT_EQ(img.width, 17u);
  EXPECT_EQ(img.height, 9u);
  EXPECT_EQ(px[(4 * 17 + 3) * 3 + 0], 200);
  EXPECT_EQ(px[0], 10);
  EXPECT_FALSE(robot::app::write_png("/nonexistent/dir/x.png", c, &err));
  EXPECT_NE(err.find("cannot write"), std::string::npos);
}
