#pragma once
// ROS 2 message types robotd records, as ros2msg schema text and CDR serialisers, so Foxglove and
// the ROS 2 tools open the logs. The project's own types (robotd_msgs/...) are declared the same way.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/hal/base_command.hpp"
#include "drivers/hal/imu_sample.hpp"
#include "drivers/hal/wheel_state.hpp"

namespace robot::recording {

struct RosSchema {
  const char* name;
  const char* text;
};

extern const RosSchema kImageSchema;        // sensor_msgs/msg/Image
extern const RosSchema kImuSchema;          // sensor_msgs/msg/Imu
extern const RosSchema kOdometrySchema;     // nav_msgs/msg/Odometry
extern const RosSchema kPoseStampedSchema;  // geometry_msgs/msg/PoseStamped
extern const RosSchema kJointStateSchema;   // sensor_msgs/msg/JointState
extern const RosSchema kBaseCommandSchema;  // robotd_msgs/msg/BaseCommand
extern const RosSchema kCameraInfoSchema;   // sensor_msgs/msg/CameraInfo
extern const RosSchema kRunInfoSchema;      // robotd_msgs/msg/RunInfo
extern const RosSchema kStringSchema;       // std_msgs/msg/String
extern const RosSchema kTwistStampedSchema; // geometry_msgs/msg/TwistStamped
extern const RosSchema kOccupancyGridSchema; // nav_msgs/msg/OccupancyGrid
extern const RosSchema kPointCloud2Schema;    // sensor_msgs/msg/PointCloud2

struct Pose3 {
  double position[3] = {0, 0, 0};
  double orientation_xyzw[4] = {0, 0, 0, 1};
};

void encode_image(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, int width, int height,
                  const char* encoding, int step_bytes, const std::uint8_t* data);
void encode_imu(std::vector<std::uint8_t>& out, const hal::ImuSample& s, const char* frame_id, double gyro_var,
                double accel_var);
// twist in the child frame; cov_xyyaw: covariance of (x, y, yaw), the rest marked unknown (large).
void encode_odometry(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const char* child,
                     const Pose3& pose, const double twist_linear[3], const double twist_angular[3], const double cov_xyyaw[9]);
void encode_pose_stamped(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const Pose3& pose);
// An occupancy grid's geometry: cell size, size in cells, and where cell (0, 0)'s corner is.
struct GridInfo {
  double resolution_m = 0.1;
  std::uint32_t width = 0, height = 0;
  double origin_x_m = 0, origin_y_m = 0;
};
// cells: width x height values, row-major from the origin (-1 unknown, 0 free, 100 occupied).
void encode_occupancy_grid(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const GridInfo& info,
                           const std::int8_t* cells);
// One field of a PointCloud2 point (datatype: sensor_msgs/PointField's constants).
struct PointField {
  const char* name;
  std::uint32_t offset;
  std::uint8_t datatype;
  std::uint32_t count = 1;
};
inline constexpr std::uint8_t kPointFieldFloat32 = 7;
// An unorganised cloud (height 1) of n_points little-endian points of point_step bytes each.
// Writes into `out` only (its capacity reused: no allocation once it has held a cloud this big).
void encode_point_cloud2(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const PointField* fields,
                         std::size_t n_fields, std::uint32_t point_step, std::uint32_t n_points, const std::uint8_t* data);
// A planar body velocity: linear.x and angular.z (the rest zero).
void encode_twist_stamped(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, double linear_x,
                          double angular_z);
void encode_joint_state(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const std::vector<std::string>& names,
                        const double* position, const double* velocity, std::size_t n);
void encode_base_command(std::vector<std::uint8_t>& out, const hal::BaseCommand& c);

// Pinhole intrinsics with plumb_bob distortion (k1, k2, p1, p2, k3), no rectification.
struct CameraInfo {
  std::uint32_t width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double d[5] = {0, 0, 0, 0, 0};
};
void encode_camera_info(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const CameraInfo& c);
bool decode_camera_info(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, CameraInfo& c);

// Decoding of what replay needs (returns false on a malformed message).
bool decode_joint_state(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::vector<double>& position,
                        std::vector<double>& velocity);
bool decode_imu(const std::uint8_t* data, std::size_t n, hal::ImuSample& s);
bool decode_odometry_pose(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& pose);
// The pose and the twist (in the child frame).
bool decode_odometry(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& pose, double twist_linear[3],
                     double twist_angular[3]);
bool decode_pose_stamped(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& pose);
bool decode_image_header(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::uint32_t& width,
                         std::uint32_t& height, std::string& encoding);

// The whole image: header fields and a pointer to its rows (into `data`).
bool decode_image(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::uint32_t& width, std::uint32_t& height,
                  std::string& encoding, std::uint32_t& step, const std::uint8_t*& pixels);

bool decode_base_command(const std::uint8_t* data, std::size_t n, hal::BaseCommand& c);

// What robotd ran, once at the start of a recording: enough for a replay to rebuild the same robot.
struct RunInfo {
  std::string robot;
  std::string scenario;
  std::uint64_t seed = 0;
  bool simulated = false;  // the simulator ran (a scenario), not a robot
};
void encode_run_info(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const RunInfo& info);
bool decode_run_info(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, RunInfo& info);

// A text document (e.g. a model in YAML) as std_msgs/String.
void encode_string(std::vector<std::uint8_t>& out, const std::string& text);
bool decode_string(const std::uint8_t* data, std::size_t n, std::string& text);

Pose3 planar_pose(double x, double y, double yaw);

// Whether a message of a schema robotd records decodes (CDR encoding): what `robot info` counts as
// undecodable. Unknown for other schemas or encodings, which nothing here can judge. A decoded
// message's header stamp goes to *stamp_ns if given.
enum class MessageCheck : std::uint8_t { Decoded, Undecodable, Unknown };
MessageCheck check_message(const std::string& schema_name, const std::string& message_encoding, const std::uint8_t* data,
                           std::size_t n, std::int64_t* stamp_ns = nullptr);

}  // namespace robot::recording
