// A ROS 2 node's view of robotd, without ROS 2: a plain Cyclone DDS program whose types come from
// the ROS 2 IDL of nav_msgs/Odometry, sensor_msgs/Imu and geometry_msgs/Twist (tests/ros2_dds/idl,
// compiled by Debian's idlc at build time). It shares nothing with robotd's code: if robotd's topic
// names, type names, QoS or CDR layout differed from ROS 2's, this program would not match its
// writers or would decode nonsense.
//
//   ros2_peer --domain D --out FILE [--wait-s W] [--listen-s L]
//             [--drive-s S --linear V --angular W] [--silent-s Q]
//
// Waits up to W s for robotd's rt/odom writer, listens L s, then publishes a Twist on rt/cmd_vel at
// 20 Hz for S s and falls silent for Q s, still listening. Writes one line per /odom message to FILE
// ("odom stamp_ns rx_ns x y vx wz") and prints a JSON summary as its last line. Exit 0, or 1 when
// robotd's writers never appeared.
#include <dds/dds.h>
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

extern "C" {
#include "geometry_msgs/msg/Twist.h"
#include "nav_msgs/msg/Odometry.h"
#include "sensor_msgs/msg/Imu.h"
}

namespace {

long long mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

void sleep_ms(int ms) {
  timespec ts{ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&ts, nullptr);
}

struct Endpoint {
  std::string type;
  bool reliable = false;
  int depth = 0;
};

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  double wait_s = 30, listen_s = 3, drive_s = 0, silent_s = 0, linear = 0, angular = 0;
  const char* out_path = nullptr;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const char* v = argv[i + 1];
    if (a == "--domain") domain = std::atoi(v);
    else if (a == "--out") out_path = v;
    else if (a == "--wait-s") wait_s = std::atof(v);
    else if (a == "--listen-s") listen_s = std::atof(v);
    else if (a == "--drive-s") drive_s = std::atof(v);
    else if (a == "--silent-s") silent_s = std::atof(v);
    else if (a == "--linear") linear = std::atof(v);
    else if (a == "--angular") angular = std::atof(v);
    else {
      std::fprintf(stderr, "ros2_peer: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  FILE* out = out_path ? std::fopen(out_path, "w") : nullptr;
  if (out_path && !out) {
    std::fprintf(stderr, "ros2_peer: cannot write %s\n", out_path);
    return 2;
  }

  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "ros2_peer: dds_create_participant: %s\n", dds_strretcode(pp));
    return 2;
  }
  // ROS 2's QoS as a node would ask: odometry with the default profile (reliable, keep last 10),
  // the IMU with the sensor-data profile (best effort, keep last 5), cmd_vel default.
  dds_qos_t* rel = dds_create_qos();
  dds_qset_reliability(rel, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(rel, DDS_HISTORY_KEEP_LAST, 10);
  dds_qos_t* be = dds_create_qos();
  dds_qset_reliability(be, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(be, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t odom_t = dds_create_topic(pp, &nav_msgs_msg_dds__Odometry__desc, "rt/odom", nullptr, nullptr);
  const dds_entity_t imu_t = dds_create_topic(pp, &sensor_msgs_msg_dds__Imu__desc, "rt/imu", nullptr, nullptr);
  const dds_entity_t cmd_t = dds_create_topic(pp, &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", nullptr, nullptr);
  const dds_entity_t odom_r = dds_create_reader(pp, odom_t, rel, nullptr);
  const dds_entity_t imu_r = dds_create_reader(pp, imu_t, be, nullptr);
  const dds_entity_t cmd_w = dds_create_writer(pp, cmd_t, rel, nullptr);
  // What robotd's writers announce (topic, type name, QoS), from DDS discovery itself.
  const dds_entity_t pubs = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (odom_r < 0 || imu_r < 0 || cmd_w < 0 || pubs < 0) {
    std::fprintf(stderr, "ros2_peer: cannot create the DDS entities\n");
    return 2;
  }
  std::map<std::string, Endpoint> seen;
  auto take_publications = [&] {
    void* s[8] = {};
    dds_sample_info_t si[8];
    const dds_return_t n = dds_take(pubs, s, si, 8, 8);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!si[i].valid_data) continue;
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(s[i]);
      Endpoint ep;
      ep.type = e->type_name ? e->type_name : "";
      dds_reliability_kind_t k{};
      dds_duration_t blk = 0;
      if (e->qos && dds_qget_reliability(e->qos, &k, &blk)) ep.reliable = k == DDS_RELIABILITY_RELIABLE;
      dds_history_kind_t hk{};
      int32_t depth = 0;
      if (e->qos && dds_qget_history(e->qos, &hk, &depth)) ep.depth = depth;
      if (e->topic_name) seen[e->topic_name] = ep;
    }
    if (n > 0) dds_return_loan(pubs, s, n);
  };

  // Wait for robotd: its odom writer matched to our reader.
  const long long t0 = mono_ns();
  bool matched = false;
  while (mono_ns() - t0 < static_cast<long long>(wait_s * 1e9)) {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(odom_r, &st);
    take_publications();
    if (st.current_count > 0) {
      matched = true;
      break;
    }
    sleep_ms(20);
  }

  long long odom_n = 0, imu_n = 0, odom_first = 0, odom_last = 0, imu_first = 0, imu_last = 0;
  long long first_cmd = 0, last_cmd = 0, cmd_sent = 0, next_cmd = 0;
  double accel_norm_sum = 0, quat_err_max = 0;
  std::string odom_frame, odom_child;
  const long long t_listen = mono_ns();
  const long long t_drive = t_listen + static_cast<long long>(listen_s * 1e9);
  const long long t_silent = t_drive + static_cast<long long>(drive_s * 1e9);
  const long long t_end = t_silent + static_cast<long long>(silent_s * 1e9);
  void* samples[16] = {};
  dds_sample_info_t info[16];
  while (matched && mono_ns() < t_end) {
    const long long now = mono_ns();
    if (drive_s > 0 && now >= t_drive && now < t_silent && now >= next_cmd) {
      geometry_msgs_msg_dds__Twist_ tw{};
      tw.linear.x = linear;
      tw.angular.z = angular;
      if (dds_write(cmd_w, &tw) == DDS_RETCODE_OK) {
        if (!first_cmd) first_cmd = now;
        last_cmd = mono_ns();
        ++cmd_sent;
      }
      next_cmd = now + 50000000LL;  // 20 Hz
    }
    dds_return_t n = dds_take(odom_r, samples, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* o = static_cast<const nav_msgs_msg_dds__Odometry_*>(samples[i]);
      const long long rx = mono_ns();
      if (!odom_n) odom_first = rx;
      odom_last = rx;
      ++odom_n;
      if (odom_frame.empty() && o->header.frame_id) odom_frame = o->header.frame_id;
      if (odom_child.empty() && o->child_frame_id) odom_child = o->child_frame_id;
      const long long stamp = static_cast<long long>(o->header.stamp.sec) * 1000000000LL + o->header.stamp.nanosec;
      if (out)
        std::fprintf(out, "odom %lld %lld %.9f %.9f %.9f %.9f\n", stamp, rx, o->pose.pose.position.x, o->pose.pose.position.y,
                     o->twist.twist.linear.x, o->twist.twist.angular.z);
    }
    if (n > 0) dds_return_loan(odom_r, samples, n);
    n = dds_take(imu_r, samples, info, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!info[i].valid_data) continue;
      const auto* m = static_cast<const sensor_msgs_msg_dds__Imu_*>(samples[i]);
      const long long rx = mono_ns();
      if (!imu_n) imu_first = rx;
      imu_last = rx;
      ++imu_n;
      const auto& a = m->linear_acceleration;
      accel_norm_sum += std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
      const auto& q = m->orientation;
      quat_err_max = std::fmax(quat_err_max, std::fabs(std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) - 1.0));
    }
    if (n > 0) dds_return_loan(imu_r, samples, n);
    take_publications();
    sleep_ms(2);
  }
  dds_publication_matched_status_t cst{};
  dds_get_publication_matched_status(cmd_w, &cst);
  if (out) std::fclose(out);

  auto rate = [](long long n, long long a, long long b) { return n > 1 && b > a ? (n - 1) * 1e9 / static_cast<double>(b - a) : 0.0; };
  std::string pubs_json;
  for (const auto& [topic, ep] : seen) {
    if (topic.rfind("rt/", 0) != 0) continue;
    if (!pubs_json.empty()) pubs_json += ",";
    pubs_json += "\"" + json_escape(topic) + "\":{\"type\":\"" + json_escape(ep.type) + "\",\"reliable\":" + (ep.reliable ? "true" : "false") +
                 ",\"depth\":" + std::to_string(ep.depth) + "}";
  }
  std::printf(
      "{\"matched\":%s,\"publications\":{%s},\"odom_received\":%lld,\"odom_rate_hz\":%.3f,\"odom_frame_id\":\"%s\","
      "\"odom_child_frame_id\":\"%s\",\"imu_received\":%lld,\"imu_rate_hz\":%.3f,\"imu_accel_norm_mean\":%.4f,"
      "\"imu_quaternion_norm_error_max\":%.3g,\"cmd_sent\":%lld,\"cmd_matched_readers\":%u,\"first_cmd_ns\":%lld,\"last_cmd_ns\":%lld}\n",
      matched ? "true" : "false", pubs_json.c_str(), odom_n, rate(odom_n, odom_first, odom_last), json_escape(odom_frame).c_str(),
      json_escape(odom_child).c_str(), imu_n, rate(imu_n, imu_first, imu_last), imu_n ? accel_norm_sum / static_cast<double>(imu_n) : 0.0,
      quat_err_max, cmd_sent, cst.total_count, first_cmd, last_cmd);
  dds_delete_qos(rel);
  dds_delete_qos(be);
  dds_delete(pp);
  return matched ? 0 : 1;
}
