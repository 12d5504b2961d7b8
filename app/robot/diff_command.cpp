#include "app/robot/diff_command.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "app/replay/recording_diff.hpp"
#include "app/report/canvas.hpp"
#include "app/report/json_writer.hpp"
#include "app/report/plot_frame.hpp"

namespace robot::app {

namespace {
const char* kUsage =
    "usage: robot diff A.mcap B.mcap [--channel TOPIC] [--plot OUT.png] [--json]\n"
    "  compares two recordings channel by channel: messages matched in order, the first that differs,\n"
    "  and for poses (Odometry, PoseStamped) the largest position and yaw difference. --channel limits\n"
    "  the comparison to one topic; --plot draws that pose channel (default: the first differing one)\n"
    "  from both runs, top view. exit 0 identical, 1 different, 2 bad arguments or file\n";

bool plot(const std::string& path, const ChannelDiff& d, const std::string& a, const std::string& b, std::string* error) {
  PlotFrame f;
  for (const auto* track : {&d.track_a, &d.track_b})
    for (const PlanarSample& p : *track) f.grow(p.x_m, p.y_m);
  const int W = 900, H = 760;
  Canvas c(W, H);
  char title[200];
  std::snprintf(title, sizeof title, "%s: max difference %.4f m, %.3f deg", d.topic.c_str(), d.max_position_difference_m,
                d.max_yaw_difference_rad * 180 / M_PI);
  f.draw_axes(c, title, 0.3);
  const Rgb ca{40, 90, 200}, cb{220, 60, 40}, ink{30, 30, 30};
  auto track = [&](const std::vector<PlanarSample>& t, Rgb colour, int width) {
    for (std::size_t i = 1; i < t.size(); ++i) c.line(f.px(t[i - 1].x_m), f.py(t[i - 1].y_m), f.px(t[i].x_m), f.py(t[i].y_m), colour, width);
  };
  track(d.track_a, ca, 3);
  track(d.track_b, cb, 1);
  c.line(W - 520, 39, W - 496, 39, ca, 3);
  c.text(W - 490, 36, ("A " + a).substr(0, 40), ink);
  c.line(W - 250, 39, W - 226, 39, cb, 1);
  c.text(W - 220, 36, ("B " + b).substr(0, 36), ink);
  return write_png(path, c, error);
}
}  // namespace

int diff_command(int argc, char** argv) {
  std::string files[2], channel, plot_path;
  int nfiles = 0;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      json = true;
    } else if ((a == "--channel" || a == "--plot") && i + 1 < argc) {
      (a == "--channel" ? channel : plot_path) = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] != '-' && nfiles < 2) {
      files[nfiles++] = a;
    } else {
      std::fprintf(stderr, "robot diff: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (nfiles != 2) {
    std::fprintf(stderr, "robot diff: give two recordings\n%s", kUsage);
    return 2;
  }
  RecordingDiff d;
  const std::string err = diff_recordings(files[0], files[1], d);
  if (!err.empty()) {
    std::fprintf(stderr, "robot diff: %s\n", err.c_str());
    return 2;
  }
  if (!channel.empty()) {
    std::erase_if(d.common, [&](const ChannelDiff& c) { return c.topic != channel; });
    if (d.common.empty()) {
      std::fprintf(stderr, "robot diff: channel '%s' is not in both recordings\n", channel.c_str());
      return 2;
    }
    d.only_in_a.clear();
    d.only_in_b.clear();
  }
  const bool same = d.identical();
  if (!plot_path.empty()) {
    const ChannelDiff* pick = nullptr;
    for (const ChannelDiff& c : d.common)
      if (c.is_pose && (!pick || (!c.identical() && pick->identical()))) pick = &c;
    std::string perr;
    if (!pick) {
      std::fprintf(stderr, "robot diff: no pose channel to plot\n");
      return 2;
    }
    if (!plot(plot_path, *pick, files[0], files[1], &perr)) {
      std::fprintf(stderr, "robot diff: %s\n", perr.c_str());
      return 2;
    }
  }
  if (json) {
    JsonWriter j;
    j.begin_object().value("a", files[0]).value("b", files[1]).value("identical", same);
    j.begin_array("channels");
    for (const ChannelDiff& c : d.common) {
      j.begin_object().value("topic", c.topic).value("schema", c.schema).value("identical", c.identical());
      j.value("messages_a", c.messages_a).value("messages_b", c.messages_b).value("differing_messages", c.differing);
      if (c.first_difference >= 0) {
        j.value("first_difference_index", c.first_difference).value("first_difference_time_s", static_cast<double>(c.first_difference_ns) * 1e-9);
      } else {
        j.null("first_difference_index").null("first_difference_time_s");
      }
      if (c.is_pose) {
        j.value("max_position_difference_m", c.max_position_difference_m).value("max_yaw_difference_deg", c.max_yaw_difference_rad * 180 / M_PI);
      }
      j.end_object();
    }
    j.end_array();
    j.begin_array("only_in_a");
    for (const std::string& t : d.only_in_a) j.value(nullptr, t);
    j.end_array();
    j.begin_array("only_in_b");
    for (const std::string& t : d.only_in_b) j.value(nullptr, t);
    j.end_array();
    j.end_object();
    std::string s = j.line();
    std::printf("%s\n", s.c_str());
  } else {
    for (const ChannelDiff& c : d.common) {
      if (c.identical()) {
        std::printf("  same  %-40s %llu messages\n", c.topic.c_str(), static_cast<unsigned long long>(c.messages_a));
        continue;
      }
      std::printf("  DIFF  %-40s %llu vs %llu messages, %llu differ, first at #%lld (%.3f s)", c.topic.c_str(),
                  static_cast<unsigned long long>(c.messages_a), static_cast<unsigned long long>(c.messages_b),
                  static_cast<unsigned long long>(c.differing), static_cast<long long>(c.first_difference),
                  static_cast<double>(c.first_difference_ns) * 1e-9);
      if (c.is_pose) std::printf(", up to %.4f m / %.3f deg apart", c.max_position_difference_m, c.max_yaw_difference_rad * 180 / M_PI);
      std::printf("\n");
    }
    for (const std::string& t : d.only_in_a) std::printf("  only in A: %s\n", t.c_str());
    for (const std::string& t : d.only_in_b) std::printf("  only in B: %s\n", t.c_str());
    std::printf("robot diff: %s\n", same ? "identical" : "different");
  }
  return same ? 0 : 1;
}

}  // namespace robot::app
