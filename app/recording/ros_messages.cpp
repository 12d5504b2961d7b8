#include "app/recording/ros_messages.hpp"

#include <cmath>

#include "app/recording/cdr.hpp"
#include "app/recording/ros_schema_text.hpp"

namespace robot::recording {

#define ROBOT_POSE_DEPS                                     \
  ROBOT_SEP "MSG: geometry_msgs/Pose\n"                     \
            "Point position\n"                              \
            "Quaternion orientation\n" ROBOT_SEP            \
            "MSG: geometry_msgs/Point\n"                    \
            "float64 x\nfloat64 y\nfloat64 z\n" ROBOT_SEP   \
            "MSG: geometry_msgs/Quaternion\n"               \
            "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"

const RosSchema kImageSchema{"sensor_msgs/msg/Image",
                             "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
                             "uint32 step\nuint8[] data\n" ROBOT_HEADER_DEPS};
const RosSchema kImuSchema{"sensor_msgs/msg/Imu",
                           "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
                           "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
                           "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n" ROBOT_HEADER_DEPS
                           ROBOT_SEP "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n" ROBOT_SEP
                           "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"};
const RosSchema kOdometrySchema{"nav_msgs/msg/Odometry",
                                "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
                                "geometry_msgs/TwistWithCovariance twist\n" ROBOT_HEADER_DEPS ROBOT_SEP
                                "MSG: geometry_msgs/PoseWithCovariance\nPose pose\nfloat64[36] covariance\n" ROBOT_POSE_DEPS ROBOT_SEP
                                "MSG: geometry_msgs/TwistWithCovariance\nTwist twist\nfloat64[36] covariance\n" ROBOT_SEP
                                "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular\n" ROBOT_SEP
                                "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"};
const RosSchema kPoseStampedSchema{"geometry_msgs/msg/PoseStamped",
                                   "std_msgs/Header header\nPose pose\n" ROBOT_HEADER_DEPS ROBOT_POSE_DEPS};
const RosSchema kTwistStampedSchema{"geometry_msgs/msg/TwistStamped",
                                    "std_msgs/Header header\nTwist twist\n" ROBOT_HEADER_DEPS ROBOT_SEP
                                    "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular\n" ROBOT_SEP
                                    "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"};
const RosSchema kOccupancyGridSchema{"nav_msgs/msg/OccupancyGrid",
                                     "std_msgs/Header header\nMapMetaData info\nint8[] data\n" ROBOT_HEADER_DEPS ROBOT_SEP
                                     "MSG: nav_msgs/MapMetaData\nbuiltin_interfaces/Time map_load_time\nfloat32 resolution\n"
                                     "uint32 width\nuint32 height\ngeometry_msgs/Pose origin\n" ROBOT_POSE_DEPS};
const RosSchema kPointCloud2Schema{"sensor_msgs/msg/PointCloud2",
                                   "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\n"
                                   "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"
                                   ROBOT_HEADER_DEPS ROBOT_SEP
                                   "MSG: sensor_msgs/PointField\nuint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\n"
                                   "uint8 UINT16  = 4\nuint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\n"
                                   "uint8 FLOAT64 = 8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n"};
const RosSchema kJointStateSchema{"sensor_msgs/msg/JointState",
                                  "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"
                                  ROBOT_HEADER_DEPS};
const RosSchema kBaseCommandSchema{"robotd_msgs/msg/BaseCommand",
                                   "# Wheel angular rate targets for a differential-drive base (left, right).\n"
                                   "std_msgs/Header header\nfloat64[2] wheel_rate_radps\nbool enable\n" ROBOT_HEADER_DEPS};

const RosSchema kCameraInfoSchema{
    "sensor_msgs/msg/CameraInfo",
    "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\nfloat64[9] k\nfloat64[9] r\n"
    "float64[12] p\nuint32 binning_x\nuint32 binning_y\nsensor_msgs/RegionOfInterest roi\n" ROBOT_HEADER_DEPS ROBOT_SEP
    "MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"};

const RosSchema kRunInfoSchema{"robotd_msgs/msg/RunInfo",
                               "# What robotd ran: enough for a replay to rebuild the same robot.\n"
                               "std_msgs/Header header\nstring robot\nstring scenario\nuint64 seed\nbool simulated\n" ROBOT_HEADER_DEPS};

const RosSchema kStringSchema{"std_msgs/msg/String", "string data\n"};

namespace {
void header(CdrWriter& w, std::int64_t stamp_ns, const char* frame) {
  w.stamp(stamp_ns);
  w.str(frame);
}
void pose(CdrWriter& w, const Pose3& p) {
  for (double v : p.position) w.put<double>(v);
  for (double v : p.orientation_xyzw) w.put<double>(v);
}
}  // namespace

Pose3 planar_pose(double x, double y, double yaw) {
  Pose3 p;
  p.position[0] = x;
  p.position[1] = y;
  p.orientation_xyzw[2] = std::sin(0.5 * yaw);
  p.orientation_xyzw[3] = std::cos(0.5 * yaw);
  return p;
}

void encode_image(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, int width, int height,
                  const char* encoding, int step_bytes, const std::uint8_t* data) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(height));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(width));
  w.str(encoding);
  w.put<std::uint8_t>(0);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(step_bytes));
  w.bytes(data, static_cast<std::size_t>(step_bytes) * static_cast<std::size_t>(height));
}

void encode_imu(std::vector<std::uint8_t>& out, const hal::ImuSample& s, const char* frame_id, double gyro_var,
                double accel_var) {
  CdrWriter w(out);
  header(w, s.timestamp_ns, frame_id);
  for (double v : s.orientation_xyzw) w.put<double>(v);
  for (int i = 0; i < 9; ++i) w.put<double>(s.has_orientation ? (i % 4 == 0 ? 1e-4 : 0.0) : (i == 0 ? -1.0 : 0.0));
  for (double v : s.rate_of_turn_radps) w.put<double>(v);
  for (int i = 0; i < 9; ++i) w.put<double>(i % 4 == 0 ? gyro_var : 0.0);
  for (double v : s.acceleration_mps2) w.put<double>(v);
  for (int i = 0; i < 9; ++i) w.put<double>(i % 4 == 0 ? accel_var : 0.0);
}

void encode_odometry(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const char* child,
                     const Pose3& p, const double lin[3], const double ang[3], const double cov[9]) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  w.str(child);
  pose(w, p);
  // 6x6 over (x, y, z, roll, pitch, yaw): planar entries from cov, the others "unknown" (large).
  const int map[3] = {0, 1, 5};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      double v = (r == c) ? 1e6 : 0.0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (map[i] == r && map[j] == c) v = cov ? cov[i * 3 + j] : (r == c ? 1e6 : 0.0);
      w.put<double>(v);
    }
  for (int i = 0; i < 3; ++i) w.put<double>(lin[i]);
  for (int i = 0; i < 3; ++i) w.put<double>(ang[i]);
  for (int i = 0; i < 36; ++i) w.put<double>(i % 7 == 0 ? 1e-3 : 0.0);
}

void encode_pose_stamped(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const Pose3& p) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  pose(w, p);
}

void encode_twist_stamped(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, double linear_x,
                          double angular_z) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  for (double v : {linear_x, 0.0, 0.0, 0.0, 0.0, angular_z}) w.put<double>(v);
}

void encode_occupancy_grid(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const GridInfo& info,
                           const std::int8_t* cells) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  w.stamp(stamp_ns);  // map_load_time: the map is built as the robot drives, so it is the header's stamp
  w.put<float>(static_cast<float>(info.resolution_m));
  w.put<std::uint32_t>(info.width);
  w.put<std::uint32_t>(info.height);
  Pose3 origin;
  origin.position[0] = info.origin_x_m;
  origin.position[1] = info.origin_y_m;
  pose(w, origin);
  const std::size_t n = static_cast<std::size_t>(info.width) * info.height;
  w.bytes(cells, n);  // int8[]: a length and the bytes, as uint8[]
}

void encode_point_cloud2(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const PointField* fields,
                         std::size_t n_fields, std::uint32_t point_step, std::uint32_t n_points, const std::uint8_t* data) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  w.put<std::uint32_t>(1);         // height: unorganised
  w.put<std::uint32_t>(n_points);  // width
  w.put<std::uint32_t>(static_cast<std::uint32_t>(n_fields));
  for (std::size_t i = 0; i < n_fields; ++i) {
    w.str(fields[i].name);
    w.put<std::uint32_t>(fields[i].offset);
    w.put<std::uint8_t>(fields[i].datatype);
    w.put<std::uint32_t>(fields[i].count);
  }
  w.put<std::uint8_t>(0);  // is_bigendian
  w.put<std::uint32_t>(point_step);
  w.put<std::uint32_t>(point_step * n_points);  // row_step: the one row
  w.bytes(data, static_cast<std::size_t>(point_step) * n_points);
  w.put<std::uint8_t>(1);  // is_dense: no invalid points
}

void encode_joint_state(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const std::vector<std::string>& names,
                        const double* position, const double* velocity, std::size_t n) {
  CdrWriter w(out);
  header(w, stamp_ns, "");
  w.put<std::uint32_t>(static_cast<std::uint32_t>(names.size()));
  for (const std::string& s : names) w.str(s);
  w.sequence(position, n);
  w.sequence(velocity, velocity ? n : 0);
  w.put<std::uint32_t>(0);  // effort: none
}

void encode_base_command(std::vector<std::uint8_t>& out, const hal::BaseCommand& c) {
  CdrWriter w(out);
  header(w, c.timestamp_ns, "base_link");
  w.put<double>(c.wheel_rate_radps[0]);
  w.put<double>(c.wheel_rate_radps[1]);
  w.put<std::uint8_t>(c.enable ? 1 : 0);
}

void encode_run_info(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const RunInfo& info) {
  CdrWriter w(out);
  header(w, stamp_ns, "");
  w.str(info.robot);
  w.str(info.scenario);
  w.put<std::uint64_t>(info.seed);
  w.put<std::uint8_t>(info.simulated ? 1 : 0);
}

bool decode_run_info(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, RunInfo& info) {
  CdrReader r(data, n);
  std::string frame;
  std::uint8_t simulated = 2;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.str(info.robot) || !r.str(info.scenario) || !r.get(info.seed) || !r.get(simulated))
    return false;
  info.simulated = simulated == 1;
  return r.ok() && simulated <= 1 && r.left() < 4;
}

void encode_string(std::vector<std::uint8_t>& out, const std::string& text) {
  CdrWriter w(out);
  w.str(text);
}

bool decode_string(const std::uint8_t* data, std::size_t n, std::string& text) {
  CdrReader r(data, n);
  return r.str(text) && r.ok() && r.left() < 4;
}

bool decode_joint_state(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::vector<double>& position,
                        std::vector<double>& velocity) {
  CdrReader r(data, n);
  std::string frame;
  std::uint32_t count = 0;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.get(count) || count > 64) return false;
  for (std::uint32_t i = 0; i < count; ++i) {
    std::string name;
    if (!r.str(name)) return false;
  }
  auto seq = [&](std::vector<double>& v) {
    std::uint32_t k = 0;
    if (!r.get(k) || k > 64) return false;
    v.resize(k);
    for (double& x : v)
      if (!r.get(x)) return false;
    return true;
  };
  return seq(position) && seq(velocity) && r.ok();
}

bool decode_imu(const std::uint8_t* data, std::size_t n, hal::ImuSample& s) {
  CdrReader r(data, n);
  std::string frame;
  double skip = 0;
  if (!r.stamp(s.timestamp_ns) || !r.str(frame)) return false;
  for (double& v : s.orientation_xyzw) r.get(v);
  for (int i = 0; i < 9; ++i) r.get(skip);
  for (double& v : s.rate_of_turn_radps) r.get(v);
  for (int i = 0; i < 9; ++i) r.get(skip);
  for (double& v : s.acceleration_mps2) r.get(v);
  for (int i = 0; i < 9; ++i) r.get(skip);
  return r.ok();
}

bool decode_pose_stamped(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& p) {
  CdrReader r(data, n);
  std::string frame;
  if (!r.stamp(stamp_ns) || !r.str(frame)) return false;
  for (double& v : p.position) r.get(v);
  for (double& v : p.orientation_xyzw) r.get(v);
  return r.ok();
}

bool decode_odometry_pose(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& p) {
  CdrReader r(data, n);
  std::string frame, child;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.str(child)) return false;
  for (double& v : p.position) r.get(v);
  for (double& v : p.orientation_xyzw) r.get(v);
  return r.ok();
}

bool decode_odometry(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, Pose3& p, double twist_linear[3],
                     double twist_angular[3]) {
  CdrReader r(data, n);
  std::string frame, child;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.str(child)) return false;
  for (double& v : p.position) r.get(v);
  for (double& v : p.orientation_xyzw) r.get(v);
  double skip = 0;
  for (int i = 0; i < 36; ++i) r.get(skip);  // the pose covariance
  for (int i = 0; i < 3; ++i) r.get(twist_linear[i]);
  for (int i = 0; i < 3; ++i) r.get(twist_angular[i]);
  return r.ok();
}

void encode_camera_info(std::vector<std::uint8_t>& out, std::int64_t stamp_ns, const char* frame_id, const CameraInfo& c) {
  CdrWriter w(out);
  header(w, stamp_ns, frame_id);
  w.put<std::uint32_t>(c.height);
  w.put<std::uint32_t>(c.width);
  w.str("plumb_bob");
  w.sequence(c.d, 5);
  const double k[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[12] = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  for (double v : k) w.put<double>(v);
  for (double v : r) w.put<double>(v);
  for (double v : p) w.put<double>(v);
  w.put<std::uint32_t>(0);
  w.put<std::uint32_t>(0);
  for (int i = 0; i < 4; ++i) w.put<std::uint32_t>(0);
  w.put<std::uint8_t>(0);
}

bool decode_camera_info(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, CameraInfo& c) {
  CdrReader r(data, n);
  std::string frame, model;
  std::uint32_t nd = 0;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.get(c.height) || !r.get(c.width) || !r.str(model) || !r.get(nd)) return false;
  if (nd > 16) return false;
  for (std::uint32_t i = 0; i < nd; ++i) {
    double v = 0;
    if (!r.get(v)) return false;
    if (i < 5) c.d[i] = v;
  }
  double k[9];
  for (double& v : k)
    if (!r.get(v)) return false;
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  return c.width > 0 && c.height > 0 && c.fx > 0 && c.fy > 0 && std::isfinite(c.cx) && std::isfinite(c.cy);
}

bool decode_image(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::uint32_t& width, std::uint32_t& height,
                  std::string& encoding, std::uint32_t& step, const std::uint8_t*& pixels) {
  CdrReader r(data, n);
  std::string frame;
  std::uint8_t be = 0;
  std::uint32_t len = 0;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.get(height) || !r.get(width) || !r.str(encoding) || !r.get(be) || !r.get(step))
    return false;
  pixels = r.bytes(len);
  return pixels != nullptr && len == static_cast<std::uint64_t>(step) * height && be == 0;
}

bool decode_image_header(const std::uint8_t* data, std::size_t n, std::int64_t& stamp_ns, std::uint32_t& width,
                         std::uint32_t& height, std::string& encoding) {
  CdrReader r(data, n);
  std::string frame;
  std::uint8_t be = 0;
  std::uint32_t step = 0, len = 0;
  if (!r.stamp(stamp_ns) || !r.str(frame) || !r.get(height) || !r.get(width) || !r.str(encoding) || !r.get(be) || !r.get(step))
    return false;
  return r.bytes(len) != nullptr && len == static_cast<std::uint64_t>(step) * height;
}

}  // namespace robot::recording
