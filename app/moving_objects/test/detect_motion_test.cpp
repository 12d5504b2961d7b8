// Real data: `robot detect-motion` on OpenCV's pedestrian video (vtest.avi, opencv-doc). On frame
// 200 six people walk; their boxes below were read off the frame by eye. Each walker's centre must
// fall inside a detection, and the frame must not be cluttered with detections elsewhere.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <string>

#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

namespace {
constexpr const char* kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";
struct Box {
  int x0, y0, x1, y1;
};
}  // namespace

TEST(DetectMotion, FindsTheWalkersOfTheOpenCvPedestrianVideo) {
  struct stat st{};
  ASSERT_EQ(stat(kVideo, &st), 0) << kVideo << " is missing: scripts/dev setup installs opencv-doc";
  robot::test::RunSpec spec;
  spec.argv = {ROBOT_BIN, "detect-motion", kVideo, "--frames", "201", "--json"};
  spec.timeout_s = 240;
  const auto r = robot::test::run_process(spec);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::size_t nl = r.out.find_last_of('\n', r.out.size() >= 2 ? r.out.size() - 2 : 0);
  const robot::test::Json j = robot::test::JsonParser::parse(r.out.substr(nl == std::string::npos ? 0 : nl + 1));
  EXPECT_EQ(j["frames"].num, 201);
  EXPECT_EQ(j["width"].num, 768);
  const auto& frame = j["per_frame"].arr.at(200);
  ASSERT_EQ(frame["frame"].num, 200);
  const auto& dets = frame["detections"].arr;
  const Box walkers[] = {{83, 153, 122, 219}, {216, 190, 251, 271}, {483, 144, 524, 224},
                         {611, 262, 660, 374}, {676, 97, 723, 157}, {698, 250, 745, 355}};
  int found = 0;
  for (const Box& w : walkers) {
    const double cx = 0.5 * (w.x0 + w.x1), cy = 0.5 * (w.y0 + w.y1);
    bool hit = false;
    for (const auto& d : dets) hit = hit || (cx >= d.arr[0].num && cx <= d.arr[2].num && cy >= d.arr[1].num && cy <= d.arr[3].num);
    EXPECT_TRUE(hit) << "walker at (" << cx << ", " << cy << ") not detected";
    found += hit;
  }
  std::printf("[ figures  ] frame 200: %d of 6 walkers found, %zu detections; %g ms per frame\n", found, dets.size(), j["ms_per_frame"].num);
  EXPECT_LE(dets.size(), 9U);
  EXPECT_GT(j["frames_with_detections"].num, 150);
}
