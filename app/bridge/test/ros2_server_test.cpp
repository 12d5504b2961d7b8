// The ROS 2 link inside one process: names and QoS as ROS 2 has them, the recorder's CDR bytes
// arriving on a DDS reader unchanged, cmd_vel reaching the teleoperation sink only when enabled.
// (The cross-process check with ROS 2 IDL types is tests/ros2_dds.)
#include "app/bridge/ros2/ros2_server.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "app/bridge/ros2/raw_cdr_type.hpp"
#include "app/recording/cdr.hpp"

namespace robot::bridge::ros2 {
namespace {

TEST(Ros2Mapping, TopicAndTypeNamesAreRos2s) {
  EXPECT_EQ(dds_topic_name("/odom"), "rt/odom");
  EXPECT_EQ(dds_topic_name("/wheels/joint_states"), "rt/wheels/joint_states");
  EXPECT_EQ(dds_topic_name("odom"), "");
  EXPECT_EQ(dds_type_name("nav_msgs/msg/Odometry"), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(dds_type_name("robotd_msgs/msg/RunInfo"), "robotd_msgs::msg::dds_::RunInfo_");
  EXPECT_EQ(dds_type_name("example_interfaces/srv/AddTwoInts"), "");
  EXPECT_EQ(dds_type_name("Odometry"), "");
}

TEST(Ros2Mapping, SensorStreamsAreBestEffortStateIsReliable) {
  EXPECT_FALSE(qos_for_schema("sensor_msgs/msg/Imu").reliable);
  EXPECT_EQ(qos_for_schema("sensor_msgs/msg/Image").depth, 5);
  EXPECT_TRUE(qos_for_schema("nav_msgs/msg/Odometry").reliable);
  EXPECT_EQ(qos_for_schema("sensor_msgs/msg/JointState").depth, 10);
}

TEST(Ros2Mapping, LoopbackConfigurationDiscoversByUnicast) {
  app::Ros2Settings s;
  EXPECT_EQ(cyclone_config_xml(s), "");  // Cyclone's own configuration (CYCLONEDDS_URI)
  s.interface = "127.0.0.1";
  const std::string x = cyclone_config_xml(s);
  EXPECT_NE(x.find("address=\"127.0.0.1\""), std::string::npos);
  EXPECT_NE(x.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(x.find("<Peer Address=\"127.0.0.1\"/>"), std::string::npos);
  s.interface = "eth0";
  EXPECT_NE(cyclone_config_xml(s).find("name=\"eth0\""), std::string::npos);
  EXPECT_EQ(cyclone_config_xml(s).find("Peer"), std::string::npos);
}

class CountingTeleop final : public TeleopSink {
 public:
  bool command(double v, double w, std::uint64_t) noexcept override {
    linear.store(v);
    angular.store(w);
    count.fetch_add(1);
    return true;
  }
  std::atomic<double> linear{0}, angular{0};
  std::atomic<int> count{0};
};

template <typename F>
bool eventually(F f, double seconds = 10) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

app::Ros2Settings loopback_settings(bool cmd_vel) {
  app::Ros2Settings s;
  s.enabled = true;
  s.domain_id = 120 + static_cast<int>(::getpid() % 98);  // 120-219: tests/ros2_dds takes 20-119
  s.interface = "127.0.0.1";
  s.topics = {"/odom", "/absent"};
  s.cmd_vel = cmd_vel;
  s.queue_mb = 1;
  return s;
}

std::vector<std::uint8_t> twist_cdr(double vx, double wz) {
  std::vector<std::uint8_t> b;
  recording::CdrWriter w(b);
  for (double v : {vx, 0.0, 0.0, 0.0, 0.0, wz}) w.put(v);
  return b;
}

// The same process, a second participant: a plain DDS reader / writer on ROS 2's names.
struct Peer {
  explicit Peer(int domain) {
    pp = dds_create_participant(domain, nullptr, nullptr);
    ddsi_sertype* st = make_raw_cdr_sertype("nav_msgs::msg::dds_::Odometry_");
    const dds_entity_t t = dds_create_topic_sertype(pp, "rt/odom", &st, nullptr, nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
    reader = dds_create_reader(pp, t, q, nullptr);
    ddsi_sertype* ct = make_raw_cdr_sertype("geometry_msgs::msg::dds_::Twist_");
    const dds_entity_t c = dds_create_topic_sertype(pp, "rt/cmd_vel", &ct, nullptr, nullptr, nullptr);
    cmd_type = ct;
    writer = dds_create_writer(pp, c, q, nullptr);
    dds_delete_qos(q);
  }
  ~Peer() { dds_delete(pp); }
  dds_entity_t pp = 0, reader = 0, writer = 0;
  const ddsi_sertype* cmd_type = nullptr;
};

TEST(Ros2Server, TheRecordersBytesArriveUnchangedAndCmdVelReachesTheTeleopSink) {
  LiveBus bus;
  CountingTeleop teleop;
  const app::Ros2Settings s = loopback_settings(true);
  Ros2Server server(s, bus, &teleop);
  const std::uint16_t schema = bus.add_schema("nav_msgs/msg/Odometry", "ros2msg", "");
  const std::uint16_t odom = bus.add_channel(schema, "/odom", "cdr");
  const std::uint16_t other = bus.add_channel(schema, "/ground_truth/odom", "cdr");
  ASSERT_EQ(server.start(), "");
  Peer peer(s.domain_id);
  ASSERT_TRUE(eventually([&] {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(peer.reader, &st);
    return st.current_count > 0;
  }));
  const std::vector<std::uint8_t> msg = {0x00, 0x01, 0x00, 0x00, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  bus.write(other, 1, 1, 1, msg.data(), msg.size());  // not a configured topic: never wanted
  bus.write(odom, 2, 2, 2, msg.data(), msg.size());
  std::vector<std::uint8_t> got;
  ASSERT_TRUE(eventually([&] {
    ddsi_serdata* d = nullptr;
    dds_sample_info_t si;
    if (dds_takecdr(peer.reader, &d, 1, &si, DDS_ANY_STATE) != 1) return false;
    std::size_t n = 0;
    const std::uint8_t* p = raw_cdr_bytes(d, n);
    if (p) got.assign(p, p + n);
    ddsi_serdata_unref(d);
    return true;
  }));
  EXPECT_EQ(got, msg);
  ASSERT_TRUE(eventually([&] {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(peer.writer, &st);
    return st.current_count > 0;
  }));
  const std::vector<std::uint8_t> tw = twist_cdr(0.25, -0.5);
  ASSERT_EQ(dds_writecdr(peer.writer, make_raw_cdr_serdata(peer.cmd_type, tw.data(), tw.size())), DDS_RETCODE_OK);
  ASSERT_TRUE(eventually([&] { return teleop.count.load() > 0; }));
  EXPECT_DOUBLE_EQ(teleop.linear.load(), 0.25);
  EXPECT_DOUBLE_EQ(teleop.angular.load(), -0.5);
  server.stop();
  app::JsonWriter j;
  j.begin_object();
  server.write_report(j);
  j.end_object();
  EXPECT_NE(j.str().find("\"sent\": 1"), std::string::npos) << j.str();
  EXPECT_NE(j.str().find("not recorded in this run"), std::string::npos) << j.str();  // /absent
  EXPECT_FALSE(bus.consumers()[0]->wants(other));
}

TEST(Ros2Server, WithoutCmdVelNoSubscriptionExists) {
  LiveBus bus;
  CountingTeleop teleop;
  app::Ros2Settings s = loopback_settings(false);
  s.domain_id += 1;
  Ros2Server server(s, bus, &teleop);
  ASSERT_EQ(server.start(), "");
  Peer peer(s.domain_id);
  const std::vector<std::uint8_t> tw = twist_cdr(0.25, 0);
  for (int i = 0; i < 20; ++i) {
    dds_writecdr(peer.writer, make_raw_cdr_serdata(peer.cmd_type, tw.data(), tw.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_publication_matched_status_t st{};
  dds_get_publication_matched_status(peer.writer, &st);
  EXPECT_EQ(st.total_count, 0u);
  EXPECT_EQ(teleop.count.load(), 0);
}

}  // namespace
}  // namespace robot::bridge::ros2
