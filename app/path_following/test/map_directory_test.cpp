// The map directory: a map written and read back is the same; a missing, truncated or malformed
// part is reported naming the file; a map written over an earlier one leaves none of its files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/path_following/map_directory.hpp"

namespace robot::app {
namespace {

namespace fs = std::filesystem;

path_following::KeyImageMap small_map() {
  path_following::KeyImageMap m;
  m.camera = {64, 48, 50, 50, 31.5, 23.5};
  for (int k = 0; k < 3; ++k) {
    path_following::KeyImage key;
    key.frame_index = 10 * k;
    key.timestamp_ns = 1'000'000'000LL * k;
    key.grey.resize(64 * 48);
    for (std::size_t i = 0; i < key.grey.size(); ++i) key.grey[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(k) * 13) % 251);
    if (k > 0) {
      key.R_prev = Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitY()).toRotationMatrix();
      key.t_prev = {0.1, 0, 1.0};
    }
    m.keys.push_back(key);
  }
  for (int s = 0; s < 2; ++s) {
    path_following::Segment seg;
    for (int i = 0; i < 5; ++i) seg.points.push_back({{10.0F + i, 20.0F}, {11.5F + i, 21.0F}, {0.5F * i, -0.2F, 6.0F + s}});
    m.segments.push_back(seg);
  }
  return m;
}

class MapDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("map_dir_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST_F(MapDirectory, ASmallerMapWrittenOverALargerOneLeavesNoneOfItsFiles) {
  path_following::KeyImageMap m = small_map();
  ASSERT_EQ(write_map_directory(dir_, m), "");
  const std::uint64_t three = map_directory_bytes(dir_);
  std::ofstream(dir_ + "/notes.txt") << "kept: not a map file\n";
  m.keys.pop_back();
  m.segments.pop_back();
  ASSERT_EQ(write_map_directory(dir_, m), "");
  EXPECT_FALSE(fs::exists(dir_ + "/key_0002.png"));
  EXPECT_FALSE(fs::exists(dir_ + "/segment_0001.txt"));
  EXPECT_TRUE(fs::exists(dir_ + "/key_0001.png"));
  EXPECT_TRUE(fs::exists(dir_ + "/segment_0000.txt"));
  EXPECT_TRUE(fs::exists(dir_ + "/notes.txt"));
  EXPECT_LT(map_directory_bytes(dir_), three);
  path_following::KeyImageMap r;
  ASSERT_EQ(read_map_directory(dir_, r), "");
  EXPECT_EQ(r.keys.size(), 2u);
}

TEST_F(MapDirectory, RoundTrip) {
  path_following::KeyImageMap m = small_map();
  ASSERT_EQ(write_map_directory(dir_, m), "");
  EXPECT_TRUE(fs::exists(dir_ + "/map.yaml"));
  EXPECT_TRUE(fs::exists(dir_ + "/key_0002.png"));
  path_following::KeyImageMap r;
  ASSERT_EQ(read_map_directory(dir_, r), "");
  ASSERT_EQ(r.keys.size(), 3u);
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.keys[2].frame_index, 20);
  EXPECT_EQ(r.keys[1].timestamp_ns, 1'000'000'000LL);
  EXPECT_EQ(r.keys[1].grey, m.keys[1].grey);
  EXPECT_TRUE(r.keys[2].R_prev.isApprox(m.keys[2].R_prev, 1e-9));
  EXPECT_NEAR(r.segments[1].points[4].X.z(), 7.0F, 1e-5);
  EXPECT_NEAR(r.segments[0].points[3].b.x(), 14.5F, 1e-3);
  EXPECT_DOUBLE_EQ(r.camera.fx, 50);
  EXPECT_TRUE(r.relative(0, 2).isApprox(m.relative(0, 2), 1e-9));
  EXPECT_TRUE((r.relative(2, 0) * r.relative(0, 2)).isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  EXPECT_GT(map_directory_bytes(dir_), 3u * 64u);
}

TEST_F(MapDirectory, BrokenPartsAreNamed) {
  path_following::KeyImageMap m = small_map(), r;
  EXPECT_NE(read_map_directory(dir_, r).find(dir_), std::string::npos);  // no directory
  ASSERT_EQ(write_map_directory(dir_, m), "");
  {  // a truncated points file
    std::ofstream f(dir_ + "/segment_0001.txt", std::ios::trunc);
    f << "1 2 3 4 5 6 7\n1 2 3\n";
  }
  std::string err = read_map_directory(dir_, r);
  EXPECT_NE(err.find("segment_0001.txt:2"), std::string::npos) << err;
  ASSERT_EQ(write_map_directory(dir_, m), "");
  {  // a truncated key image
    std::ifstream in(dir_ + "/key_0001.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream f(dir_ + "/key_0001.png", std::ios::binary | std::ios::trunc);
    f << bytes.substr(0, bytes.size() / 2);
  }
  err = read_map_directory(dir_, r);
  EXPECT_NE(err.find("key_0001.png"), std::string::npos) << err;
  ASSERT_EQ(write_map_directory(dir_, m), "");
  {  // malformed YAML
    std::ofstream f(dir_ + "/map.yaml", std::ios::trunc);
    f << "version: 1\ncamera: [1, 2\n";
  }
  err = read_map_directory(dir_, r);
  EXPECT_NE(err.find("map.yaml"), std::string::npos) << err;
  fs::remove(dir_ + "/map.yaml");
  err = read_map_directory(dir_, r);
  EXPECT_NE(err.find("map.yaml: missing"), std::string::npos) << err;
}

}  // namespace
}  // namespace robot::app
