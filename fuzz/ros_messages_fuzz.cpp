// libFuzzer target: arbitrary bytes as a CDR payload into every decoder of the ROS message types
// robotd records (app/recording/cdr.hpp, ros_messages.*).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app/recording/ros_messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace robot::recording;
  std::int64_t stamp = 0;
  std::vector<double> pos, vel;
  decode_joint_state(data, size, stamp, pos, vel);
  robot::hal::ImuSample imu;
  decode_imu(data, size, imu);
  Pose3 p;
  decode_odometry_pose(data, size, stamp, p);
  decode_pose_stamped(data, size, stamp, p);
  std::uint32_t w = 0, h = 0, step = 0;
  std::string enc;
  decode_image_header(data, size, stamp, w, h, enc);
  const std::uint8_t* px = nullptr;
  if (decode_image(data, size, stamp, w, h, enc, step, px)) {
    // The rows it hands out must lie inside the message.
    if (px < data || static_cast<std::size_t>(px - data) + static_cast<std::size_t>(step) * h > size) __builtin_trap();
  }
  CameraInfo ci;
  decode_camera_info(data, size, stamp, ci);
  robot::hal::BaseCommand c;
  decode_base_command(data, size, c);
  for (const RosSchema* s : {&kImageSchema, &kImuSchema, &kOdometrySchema, &kPoseStampedSchema, &kJointStateSchema,
                             &kBaseCommandSchema, &kCameraInfoSchema, &kPointCloud2Schema, &kOccupancyGridSchema})
    check_message(s->name, "cdr", data, size, &stamp);
  return 0;
}
