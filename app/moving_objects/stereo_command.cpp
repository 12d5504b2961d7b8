// robot stereo LEFT RIGHT: dense disparity of a rectified pair (SAD block matching, uniqueness,
// texture and left-right checks) as a KITTI 16-bit PNG (disparity x 256, 0 = invalid).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "app/moving_objects/moving_objects_commands.hpp"
#include "app/moving_objects/tool_input.hpp"
#include "app/report/json_writer.hpp"
#include "estimation/moving_objects/block_matcher.hpp"

namespace robot::app {

namespace {
using moving_objects_tools::ToolInputError;
const char* kUsage =
    "usage: robot stereo LEFT RIGHT [--max-disparity D] [--window R] [--out disp.png] [--json]\n"
    "  dense disparity of a rectified pair; --out writes a 16-bit PNG, disparity x 256, 0 = invalid.\n";
}  // namespace

int stereo_command(int argc, char** argv) {
  std::vector<std::string> files;
  std::string out;
  bool json = false;
  robot::moving_objects::BlockMatcherParams p;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw ToolInputError{a + " needs a value"};
        return argv[++i];
      };
      if (a == "--json") json = true;
      else if (a == "--out") out = next();
      else if (a == "--max-disparity") p.max_disparity_px = static_cast<int>(moving_objects_tools::number_option("--max-disparity", next(), 1, 255));
      else if (a == "--window") p.window_radius = static_cast<int>(moving_objects_tools::number_option("--window", next(), 1, 15));
      else if (a == "-h" || a == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (!a.empty() && a[0] == '-') throw ToolInputError{"unknown option " + a};
      else files.push_back(a);
    }
    if (files.size() != 2) throw ToolInputError{"a rectified pair is needed (LEFT RIGHT)"};
    const auto [l, r] = moving_objects_tools::load_grey_pair(files[0], files[1]);
    robot::moving_objects::BlockMatcher bm;
    bm.configure(l.cols, l.rows, p);
    cv::Mat disp(l.rows, l.cols, CV_16U);
    const cv::Mat rc = r.step == l.step ? r : r.clone();
    const auto t0 = std::chrono::steady_clock::now();
    const auto st = bm.compute(l.data, rc.data, static_cast<int>(l.step), disp.ptr<std::uint16_t>());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!out.empty() && !cv::imwrite(out, disp)) throw ToolInputError{out + ": cannot write the disparity PNG"};
    double sum = 0;
    for (int y = 0; y < disp.rows; ++y)
      for (int x = 0; x < disp.cols; ++x) sum += disp.at<std::uint16_t>(y, x) / 256.0;
    if (json) {
      JsonWriter j;
      j.begin_object();
      j.value("left", files[0]);
      j.value("right", files[1]);
      j.value("width", l.cols);
      j.value("height", l.rows);
      j.value("max_disparity", p.max_disparity_px);
      j.value("valid_fraction", st.valid_fraction);
      j.value("mean_disparity_px", st.valid > 0 ? sum / st.valid : 0.0);
      j.value("ms", ms);
      if (!out.empty()) j.value("out", out);
      j.end_object();
      std::printf("%s\n", j.line().c_str());
    } else {
      std::printf("%s + %s (%dx%d): %.1f %% valid, mean disparity %.2f px, %.1f ms%s%s\n", files[0].c_str(), files[1].c_str(), l.cols, l.rows,
                  100 * st.valid_fraction, st.valid > 0 ? sum / st.valid : 0.0, ms, out.empty() ? "" : " -> ", out.c_str());
    }
    return 0;
  } catch (const ToolInputError& ex) {
    std::fprintf(stderr, "robot stereo: %s\n%s", ex.what(), kUsage);
    return 2;
  }
}

}  // namespace robot::app
