// robotd on ROS 2 over DDS, seen from a separate process (ros2_peer) that knows only the ROS 2 IDL:
// it must find robotd's topics under ROS 2's names and types, decode them to what robotd recorded,
// and its cmd_vel must drive the simulated base only when the robot file allows it, with the
// steering timeout stopping the robot once it falls silent. All DDS traffic stays on loopback:
// CYCLONEDDS_URI (inherited by both processes) and network.ros2.interface 127.0.0.1.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/recording/mcap_reader.hpp"
#include "app/recording/ros_messages.hpp"
#include "tests/support/mini_json.hpp"
#include "tests/support/run_process.hpp"

using robot::test::Json;
using robot::test::JsonParser;

namespace {

// Loopback only, discovery by unicast (Linux's lo has no multicast).
constexpr const char* kLoopbackUri =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>30</MaxAutoParticipantIndex><Peers><Peer Address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

// A domain of its own per test process, so parallel runs and other DDS users do not meet.
// Domains 20-119 (app/bridge/test takes 120-219: the two never meet in a parallel ctest run).
int test_domain(int offset) { return 20 + static_cast<int>((::getpid() * 7 + offset) % 100); }

struct OdomLine {
  long long stamp_ns = 0, rx_ns = 0;
  double x = 0, y = 0, vx = 0, wz = 0;
};

std::vector<OdomLine> read_odom_lines(const std::string& path) {
  std::vector<OdomLine> v;
  std::ifstream f(path);
  std::string tag;
  OdomLine o;
  while (f >> tag >> o.stamp_ns >> o.rx_ns >> o.x >> o.y >> o.vx >> o.wz)
    if (tag == "odom") v.push_back(o);
  return v;
}

struct PeerRun {
  std::string dir;
  Json report;
  Json peer;
  std::vector<OdomLine> odom;
  std::string robotd_err;
};

// Starts robotd with args, runs the peer beside it, waits for robotd to finish.
PeerRun run_with_peer(const std::vector<std::string>& robotd_args, const std::vector<std::string>& peer_args, const std::string& dir) {
  PeerRun r;
  r.dir = dir;
  ::setenv("CYCLONEDDS_URI", kLoopbackUri, 1);
  std::vector<std::string> argv = {ROBOTD_BIN};
  argv.insert(argv.end(), robotd_args.begin(), robotd_args.end());
  argv.insert(argv.end(), {"--report", dir, "--quiet"});
  const int pid = robot::test::spawn(argv, dir + "/robotd.err");
  EXPECT_GT(pid, 0);
  robot::test::RunSpec peer;
  peer.argv = {ROS2_PEER_BIN, "--out", dir + "/peer_odom.txt"};
  peer.argv.insert(peer.argv.end(), peer_args.begin(), peer_args.end());
  peer.timeout_s = 120;
  const robot::test::ProcessResult p = robot::test::run_process(peer);
  const int rc = robot::test::wait_exit(pid, 120);
  r.robotd_err = robot::test::read_file(dir + "/robotd.err");
  EXPECT_EQ(rc, 0) << r.robotd_err;
  EXPECT_EQ(p.exit_code, 0) << p.err << p.out;
  r.peer = JsonParser::parse(robot::test::last_line(p.out));
  r.report = JsonParser::parse(robot::test::read_file(dir + "/report.json"));
  r.odom = read_odom_lines(dir + "/peer_odom.txt");
  std::printf("peer: %s\n", robot::test::last_line(p.out).c_str());
  return r;
}

// Every loop the report has (control, base I/O, IMU, physics, the pipelines'): none allocates after
// its warm-up while the network servers run beside it.
void expect_loops_allocation_free(const Json& report) {
  int loops = 0;
  for (const auto& [key, loop] : report.obj) {
    if (key.size() < 5 || key.compare(key.size() - 5, 5, "_loop") != 0 || !loop.has("allocations_after_warmup")) continue;
    ++loops;
    EXPECT_EQ(loop["allocations_after_warmup"].num, 0.0) << key;
    std::printf("%s: allocations_after_warmup %.0f, during warm-up %.0f\n", key.c_str(), loop["allocations_after_warmup"].num,
                loop["allocations_during_warmup"].num);
  }
  EXPECT_GE(loops, 3);
  EXPECT_TRUE(report.at("allocation_counting.active").b);
}

// A robot file that is sim.yaml plus the lines given, in a data directory of its own (scenarios
// not found there come from the source tree); a scenario that stands still at its start unless
// someone steers it, with the IMU on.
std::string data_dir_with(const std::string& dir, const std::string& extra) {
  const std::string data = dir + "/data";
  ::mkdir(data.c_str(), 0755);
  ::mkdir((data + "/config").c_str(), 0755);
  ::mkdir((data + "/scenarios").c_str(), 0755);
  robot::test::write_file(data + "/config/sim.yaml", robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/sim.yaml") + "\n" + extra);
  robot::test::write_file(data + "/scenarios/ros2_idle.yaml",
                          "name: ros2_idle\n"
                          "description: The robot at its start with nowhere to go (the DDS teleoperation test).\n"
                          "mission:\n  goal_tolerance_m: 0.05\n  waypoints_m: [[0.0, 0.0]]\n"
                          "sim:\n  start_pose: [0.0, 0.0, 0.0]\n"
                          "sensors:\n  imu: {enabled: true}\n");
  return data;
}

double sim_decel_mps2() {
  const std::string y = robot::test::read_file(ROBOT_SOURCE_DIR "/app/config/sim.yaml");
  const std::size_t at = y.find("max_decel_mps2:");
  return at == std::string::npos ? 0 : std::atof(y.c_str() + at + 15);
}

}  // namespace

TEST(RobotdRos2, OdomAndImuReachAPlainDdsProgramWithRos2NamesAndTypes) {
  const std::string dir = robot::test::make_temp_dir("ros2_topics");
  const int domain = test_domain(0);
  std::vector<std::string> args = {"--sim", "patrol", "--realtime", "--duration", "14", "--ros2", std::to_string(domain), "--record",
                                   dir + "/run.mcap"};
  // Both network servers on where this build has the Foxglove one too (port 0: any free port).
  if (ROBOT_TEST_WITH_FOXGLOVE) args.insert(args.end(), {"--foxglove", "127.0.0.1:0"});
  const PeerRun r = run_with_peer(args,
                              {"--domain", std::to_string(domain), "--wait-s", "60", "--listen-s", "6"}, dir);
  ASSERT_TRUE(r.peer["matched"].b) << r.robotd_err;
  // Discovery's own account of robotd's writers: ROS 2's topic and type names and QoS profiles.
  const Json& pubs = r.peer["publications"];
  ASSERT_TRUE(pubs.has("rt/odom") && pubs.has("rt/imu")) << r.robotd_err;
  EXPECT_EQ(pubs["rt/odom"]["type"].str, "nav_msgs::msg::dds_::Odometry_");
  EXPECT_TRUE(pubs["rt/odom"]["reliable"].b);
  EXPECT_EQ(pubs["rt/odom"]["depth"].num, 10.0);
  EXPECT_EQ(pubs["rt/imu"]["type"].str, "sensor_msgs::msg::dds_::Imu_");
  EXPECT_FALSE(pubs["rt/imu"]["reliable"].b);
  EXPECT_EQ(pubs["rt/imu"]["depth"].num, 5.0);
  ASSERT_TRUE(pubs.has("rt/wheels/joint_states"));
  EXPECT_EQ(pubs["rt/wheels/joint_states"]["type"].str, "sensor_msgs::msg::dds_::JointState_");
  EXPECT_FALSE(pubs.has("rt/ground_truth/odom"));  // only the configured topics go out

  // Decoded by the IDL's own types: sane values, the frames robotd records.
  EXPECT_EQ(r.peer["odom_frame_id"].str, "odom");
  EXPECT_EQ(r.peer["odom_child_frame_id"].str, "base_link");
  EXPECT_GT(r.peer["imu_received"].num, 100.0);
  EXPECT_NEAR(r.peer["imu_accel_norm_mean"].num, 9.81, 0.5);
  EXPECT_LT(r.peer["imu_quaternion_norm_error_max"].num, 1e-3);

  // Every /odom the peer decoded is one robotd recorded, with the same position.
  std::map<long long, std::pair<double, double>> recorded;
  robot::recording::McapReader mcap;
  ASSERT_EQ(mcap.open(dir + "/run.mcap"), "");
  const std::string err = mcap.read([&](const robot::recording::McapMessageView& m) {
    if (!m.channel || m.channel->topic != "/odom") return true;
    std::int64_t stamp = 0;
    robot::recording::Pose3 pose;
    if (robot::recording::decode_odometry_pose(m.data, m.size, stamp, pose)) recorded[stamp] = {pose.position[0], pose.position[1]};
    return true;
  });
  ASSERT_EQ(err, "");
  ASSERT_GT(recorded.size(), 100u);
  ASSERT_GT(r.odom.size(), 100u);
  std::size_t found = 0;
  double max_dev = 0;
  for (const OdomLine& o : r.odom) {
    auto it = recorded.find(o.stamp_ns);
    if (it == recorded.end()) continue;
    ++found;
    max_dev = std::max({max_dev, std::fabs(it->second.first - o.x), std::fabs(it->second.second - o.y)});
  }
  EXPECT_EQ(found, r.odom.size());
  EXPECT_LT(max_dev, 1e-9);
  EXPECT_GT(r.odom.back().x * r.odom.back().x + r.odom.back().y * r.odom.back().y, 0.01);  // the patrol moved
  // Rates: what the peer received against what robotd recorded over the whole run.
  const double rec_rate = static_cast<double>(recorded.size() - 1) * 1e9 / static_cast<double>(recorded.rbegin()->first - recorded.begin()->first);
  EXPECT_NEAR(r.peer["odom_rate_hz"].num, rec_rate, 0.1 * rec_rate);
  std::printf("odom: peer %.0f messages at %.2f Hz, recorded %.2f Hz; imu: peer %.0f at %.2f Hz\n", r.peer["odom_received"].num,
              r.peer["odom_rate_hz"].num, rec_rate, r.peer["imu_received"].num, r.peer["imu_rate_hz"].num);

  // robotd's side of it.
  const Json& ros2 = r.report.at("network.ros2");
  EXPECT_EQ(ros2["domain_id"].num, static_cast<double>(domain));
  EXPECT_TRUE(ros2.at("topics./odom.published").b);
  EXPECT_GE(ros2.at("topics./odom.sent").num, r.peer["odom_received"].num);
  EXPECT_GE(ros2.at("topics./odom.matched_readers").num, 1.0);
  EXPECT_GT(ros2.at("topics./tof_odometry/odom.sent").num, 0.0);  // patrol runs the ToF odometry
  EXPECT_EQ(ros2["dropped"].num, 0.0);
  EXPECT_FALSE(ros2.at("cmd_vel.enabled").b);
  EXPECT_EQ(r.report.at("mission.steered_by").str, "waypoints");
  EXPECT_EQ(r.report.has_path("network.foxglove"), static_cast<bool>(ROBOT_TEST_WITH_FOXGLOVE));
  expect_loops_allocation_free(r.report);
}

TEST(RobotdRos2, CmdVelDrivesTheBaseWhenEnabledAndTheTimeoutStopsIt) {
  const std::string dir = robot::test::make_temp_dir("ros2_cmd_vel");
  const int domain = test_domain(1);
  const double timeout_s = 0.4;
  const std::string data = data_dir_with(dir, "network:\n  ros2:\n    cmd_vel: true\n    interface: 127.0.0.1\n"
                                              "steering:\n  timeout_s: 0.4\n");
  ::setenv("ROBOTD_DATA_DIR", data.c_str(), 1);
  const PeerRun r = run_with_peer({"--sim", "ros2_idle", "--realtime", "--duration", "12", "--ros2", std::to_string(domain)},
                              {"--domain", std::to_string(domain), "--wait-s", "60", "--listen-s", "1", "--drive-s", "3",
                               "--linear", "0.3", "--angular", "0.2", "--silent-s", "3"},
                              dir);
  ::unsetenv("ROBOTD_DATA_DIR");
  ASSERT_TRUE(r.peer["matched"].b) << r.robotd_err;
  EXPECT_GE(r.peer["cmd_matched_readers"].num, 1.0);
  const Json& cmd = r.report.at("network.ros2.cmd_vel");
  EXPECT_TRUE(cmd["enabled"].b);
  EXPECT_GE(cmd["received"].num, 0.8 * r.peer["cmd_sent"].num);
  EXPECT_EQ(cmd["malformed"].num, 0.0);
  EXPECT_EQ(r.report.at("mission.steered_by").str, "teleop");
  EXPECT_GE(r.report.at("mission.steering_timeouts").num, 1.0);
  EXPECT_GT(r.report["distance_travelled_m"].num, 0.4);  // 3 s at up to 0.3 m/s
  std::printf("teleop: distance travelled %.2f m, steering timeouts %.0f\n", r.report["distance_travelled_m"].num,
              r.report.at("mission.steering_timeouts").num);

  // From the /odom the peer received: moving while commanded, standing still soon after silence.
  const long long last_cmd = static_cast<long long>(r.peer["last_cmd_ns"].num);
  double vmax = 0;
  long long moving_until = 0;
  for (const OdomLine& o : r.odom) {
    vmax = std::max(vmax, o.vx);
    if (std::fabs(o.vx) > 0.01) moving_until = o.stamp_ns;
  }
  EXPECT_GT(vmax, 0.2);
  ASSERT_GT(moving_until, 0);
  // robotd stamps /odom on the monotonic clock the peer reads too: the stop came after the command
  // timeout (the last command was obeyed until then) and within it plus the braking time.
  const double stop_after_s = static_cast<double>(moving_until - last_cmd) * 1e-9;
  const double brake_s = vmax / sim_decel_mps2();
  std::printf("cmd_vel: %.0f sent, %.0f received; moving until %.3f s after the last command (timeout %.2f s + braking %.2f s)\n",
              r.peer["cmd_sent"].num, cmd["received"].num, stop_after_s, timeout_s, brake_s);
  EXPECT_GT(stop_after_s, 0.5 * timeout_s);
  EXPECT_LT(stop_after_s, timeout_s + brake_s + 0.25);
  expect_loops_allocation_free(r.report);
}

TEST(RobotdRos2, CmdVelIsIgnoredUnlessTheRobotFileEnablesIt) {
  const std::string dir = robot::test::make_temp_dir("ros2_no_cmd_vel");
  const int domain = test_domain(2);
  const std::string data = data_dir_with(dir, "network:\n  ros2:\n    interface: 127.0.0.1\n");
  ::setenv("ROBOTD_DATA_DIR", data.c_str(), 1);
  const PeerRun r = run_with_peer({"--sim", "ros2_idle", "--realtime", "--duration", "8", "--ros2", std::to_string(domain)},
                              {"--domain", std::to_string(domain), "--wait-s", "60", "--listen-s", "1", "--drive-s", "3",
                               "--linear", "0.3", "--silent-s", "0.5"},
                              dir);
  ::unsetenv("ROBOTD_DATA_DIR");
  ASSERT_TRUE(r.peer["matched"].b) << r.robotd_err;
  EXPECT_GT(r.peer["cmd_sent"].num, 40.0);
  EXPECT_EQ(r.peer["cmd_matched_readers"].num, 0.0);  // robotd never subscribed
  EXPECT_FALSE(r.report.at("network.ros2.cmd_vel.enabled").b);
  EXPECT_EQ(r.report.at("network.ros2.cmd_vel.received").num, 0.0);
  EXPECT_EQ(r.report.at("mission.steered_by").str, "waypoints");
  EXPECT_LT(r.report["distance_travelled_m"].num, 0.05);
  std::printf("cmd_vel disabled: distance travelled %.3f m\n", r.report["distance_travelled_m"].num);
  for (const OdomLine& o : r.odom) EXPECT_LT(std::fabs(o.vx), 0.01);
}
