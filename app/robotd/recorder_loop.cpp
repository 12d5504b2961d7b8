#include "app/robotd/recorder_loop.hpp"

#include <cmath>

#include "app/config/arm_model_yaml.hpp"
#include "app/recording/ros_messages.hpp"

namespace robot::app {

namespace rec = robot::recording;

std::string open_recording(rec::McapWriter& writer, const std::string& path) { return writer.open(path, "ros2"); }

namespace {
rec::Pose3 pose_of(const sim::SensorTruth& t) {
  rec::Pose3 p;
  for (int i = 0; i < 3; ++i) p.position[i] = t.position_m[i];
  for (int i = 0; i < 4; ++i) p.orientation_xyzw[i] = t.orientation_xyzw[i];
  return p;
}
}  // namespace

std::uint16_t RecorderLoop::channel(PublicationSink& w, const rec::RosSchema& s, const std::string& topic) {
  // One schema record per type, shared by its channels.
  auto it = schema_ids_.find(&s);
  if (it == schema_ids_.end()) it = schema_ids_.emplace(&s, w.add_schema(s.name, "ros2msg", s.text)).first;
  return w.add_channel(it->second, topic, "cdr");
}

RecorderLoop::RecorderLoop(PublicationSink& writer, SimSensorSuite& sensors, WheelQueue& wheels, SnapshotQueue& snapshots,
                           hal::Mailbox<sim::GroundTruth>& truth)
    : writer_(writer), sensors_(sensors), wheels_(wheels), snapshots_(snapshots), truth_(truth) {
  if (sensors.mono()) {
    mono_ = channel(writer, rec::kImageSchema, "/camera/mono/image");
    mono_pose_ = channel(writer, rec::kPoseStampedSchema, "/ground_truth/camera/mono/pose");
    mono_info_ = channel(writer, rec::kCameraInfoSchema, "/camera/mono/camera_info");
    mono_mount_ = channel(writer, rec::kPoseStampedSchema, "/calibration/mono_optical");
  }
  if (sensors.forward()) {
    fwd_ = channel(writer, rec::kImageSchema, "/camera/forward/image");
    fwd_pose_ = channel(writer, rec::kPoseStampedSchema, "/ground_truth/camera/forward/pose");
  }
  if (sensors.stereo()) {
    left_ = channel(writer, rec::kImageSchema, "/stereo/left/image");
    right_ = channel(writer, rec::kImageSchema, "/stereo/right/image");
    stereo_pose_ = channel(writer, rec::kPoseStampedSchema, "/ground_truth/stereo/left/pose");
  }
  if (sensors.tof()) {
    tof_depth_ = channel(writer, rec::kImageSchema, "/tof/depth");
    tof_amp_ = channel(writer, rec::kImageSchema, "/tof/amplitude");
    tof_pose_ = channel(writer, rec::kPoseStampedSchema, "/ground_truth/tof/pose");
    tof_info_ = channel(writer, rec::kCameraInfoSchema, "/tof/camera_info");
    tof_mount_ = channel(writer, rec::kPoseStampedSchema, "/calibration/tof_optical");
  }
  if (sensors.imu()) {
    imu_ = channel(writer, rec::kImuSchema, "/imu");
    imu_mount_ = channel(writer, rec::kPoseStampedSchema, "/calibration/imu_link");
  }
  wheels_ch_ = channel(writer, rec::kJointStateSchema, "/wheels/joint_states");
  odom_ = channel(writer, rec::kOdometrySchema, "/odom");
  gt_odom_ = channel(writer, rec::kOdometrySchema, "/ground_truth/odom");
  inputs_ch_ = channel(writer, rec::kSafetyInputsSchema, "/safety/inputs");
  for (std::size_t i = 0; i < sensors.actors().people(); ++i)
    people_ch_.push_back(channel(writer, rec::kOdometrySchema, "/ground_truth/people/" + std::to_string(i)));
  for (std::size_t i = 0; i < sensors.actors().arms(); ++i) {
    arm_ch_.push_back(channel(writer, rec::kJointStateSchema, "/ground_truth/arms/" + std::to_string(i) + "/joints"));
    // The arm's model as the scenario defines it, seen by the mono camera (once, with its first frame).
    if (sensors.mono()) arm_model_ch_.push_back(channel(writer, rec::kStringSchema, "/ground_truth/arms/" + std::to_string(i) + "/model"));
  }
  for (int j = 0; j < 8; ++j) arm_joint_names_.push_back("joint" + std::to_string(j));
  seq_.assign(256, 0);
}

void RecorderLoop::write(std::uint16_t ch, std::int64_t stamp_ns) {
  const auto t = static_cast<std::uint64_t>(stamp_ns < 0 ? 0 : stamp_ns);
  if (!writer_.write(ch, ++seq_[ch % seq_.size()], t, t, buf_.data(), buf_.size())) ++write_errors_;
}

void RecorderLoop::record_poses(hal::SpscQueue<sim::SensorTruth, 64>& poses, std::uint16_t ch) {
  sim::SensorTruth t;
  while (poses.try_pop(t)) {
    rec::encode_pose_stamped(buf_, t.timestamp_ns, "world", pose_of(t));
    write(ch, t.timestamp_ns);
  }
}

namespace {
// The next frame to record: the copy a pipeline handed over (it reads the device), else the device.
template <typename Pool, typename Device>
bool next_frame(Pool* source, Device& device, typename Pool::Lease& lease) {
  if (source) {
    lease = source->acquire_oldest();
    return lease.valid();
  }
  return device.read(lease) == hal::Status::Ok;
}
}  // namespace

void RecorderLoop::record_camera(sim::SimCamera* cam, hal::ImagePool* source, std::uint16_t ch, std::uint16_t pose_ch, const char* frame) {
  if (!cam) return;
  hal::ImagePool::Lease lease;
  while (next_frame(source, *cam, lease)) {
    const hal::ImageFrame& f = lease.meta();
    rec::encode_image(buf_, f.timestamp_ns, frame, f.image.width, f.image.height, "mono8", f.image.stride_bytes, f.image.data);
    write(ch, f.timestamp_ns);
  }
  if (cam != sensors_.mono() || arm_ch_.empty()) {
    record_poses(cam->truth_out(), pose_ch);
    return;
  }
  // With arms in view, their joint angles are recorded at each frame's exposure, where a tracker
  // compares its estimate.
  sim::SensorTruth t;
  while (cam->truth_out().try_pop(t)) {
    rec::encode_pose_stamped(buf_, t.timestamp_ns, "world", pose_of(t));
    write(pose_ch, t.timestamp_ns);
    record_arms(t);
  }
}

void RecorderLoop::record_arms(const sim::SensorTruth& cam_pose) {
  if (!arm_models_written_) {
    arm_models_written_ = true;
    Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
    T_world_cam.translation() = Eigen::Vector3d(cam_pose.position_m[0], cam_pose.position_m[1], cam_pose.position_m[2]);
    T_world_cam.linear() = Eigen::Quaterniond(cam_pose.orientation_xyzw[3], cam_pose.orientation_xyzw[0], cam_pose.orientation_xyzw[1],
                                              cam_pose.orientation_xyzw[2]).normalized().toRotationMatrix();
    for (std::size_t i = 0; i < arm_model_ch_.size(); ++i) {
      articulated::ArmModel m = sensors_.actors().arm_model(i);
      m.camera = sensors_.mono()->spec().intrinsics();
      m.T_world_cam = T_world_cam;
      rec::encode_string(buf_, arm_model_to_yaml(m));
      write(arm_model_ch_[i], cam_pose.timestamp_ns);
    }
  }
  const double t = sensors_.context().scenario_time_s(cam_pose.timestamp_ns);
  for (std::size_t i = 0; i < arm_ch_.size(); ++i) {
    const sim::ArmState a = sensors_.actors().arm(i, t);
    std::vector<std::string> names(arm_joint_names_.begin(), arm_joint_names_.begin() + a.joints);
    rec::encode_joint_state(buf_, cam_pose.timestamp_ns, names, a.joint_rad.data(), nullptr, static_cast<std::size_t>(a.joints));
    write(arm_ch_[i], cam_pose.timestamp_ns);
  }
}

void RecorderLoop::record_stereo() {
  sim::SimStereoCamera* st = sensors_.stereo();
  if (!st) return;
  hal::StereoPool::Lease lease;
  while (next_frame(stereo_source_, *st, lease)) {
    const hal::StereoFrame& f = lease.meta();
    rec::encode_image(buf_, f.timestamp_ns, "stereo_left_optical", f.left.width, f.left.height, "mono8", f.left.stride_bytes, f.left.data);
    write(left_, f.timestamp_ns);
    rec::encode_image(buf_, f.timestamp_ns, "stereo_right_optical", f.right.width, f.right.height, "mono8", f.right.stride_bytes, f.right.data);
    write(right_, f.timestamp_ns);
  }
  record_poses(st->truth_out(), stereo_pose_);
}

namespace {
rec::Pose3 pose_of(const Eigen::Isometry3d& T) {
  rec::Pose3 p;
  const Eigen::Quaterniond q(T.linear());
  for (int i = 0; i < 3; ++i) p.position[i] = T.translation()(i);
  p.orientation_xyzw[0] = q.x();
  p.orientation_xyzw[1] = q.y();
  p.orientation_xyzw[2] = q.z();
  p.orientation_xyzw[3] = q.w();
  return p;
}

rec::CameraInfo camera_info_of(const render::CameraIntrinsics& k) {
  rec::CameraInfo ci;
  ci.width = static_cast<std::uint32_t>(k.width);
  ci.height = static_cast<std::uint32_t>(k.height);
  ci.fx = k.fx;
  ci.fy = k.fy;
  ci.cx = k.cx;
  ci.cy = k.cy;
  const double d[5] = {k.k1, k.k2, k.p1, k.p2, k.k3};
  for (int i = 0; i < 5; ++i) ci.d[i] = d[i];
  return ci;
}
}  // namespace

void RecorderLoop::record_calibration(hal::timestamp_ns now) {
  // Once, at the start: what the robot knows of its sensors (intrinsics, where they sit in base_link).
  calibration_written_ = true;
  if (run_info_ch_ != 0) {
    rec::encode_run_info(buf_, now, run_info_);
    write(run_info_ch_, now);
  }
  if (sim::SimTof* tof = sensors_.tof()) {
    rec::encode_camera_info(buf_, now, "tof_optical", camera_info_of(tof->intrinsics()));
    write(tof_info_, now);
    rec::encode_pose_stamped(buf_, now, "base_link", pose_of(tof->spec().mount.base_to_optical()));
    write(tof_mount_, now);
  }
  if (sim::SimCamera* mono = sensors_.mono()) {
    rec::encode_camera_info(buf_, now, "mono_optical", camera_info_of(mono->spec().intrinsics()));
    write(mono_info_, now);
    // The nominal mount: the body's rocking is not part of the calibration.
    rec::encode_pose_stamped(buf_, now, "base_link", pose_of(mono->spec().mount.base_to_optical()));
    write(mono_mount_, now);
  }
  if (sim::SimImu* imu = sensors_.imu()) {
    rec::encode_pose_stamped(buf_, now, "base_link", pose_of(imu->spec().mount.base_to_link()));
    write(imu_mount_, now);
  }
}

void RecorderLoop::set_run_info(const recording::RunInfo& info) {
  run_info_ = info;
  if (run_info_ch_ == 0) run_info_ch_ = channel(writer_, rec::kRunInfoSchema, "/robotd/run_info");
}

void RecorderLoop::add_source(RecordSource& source) {
  source.open(*this);
  sources_.push_back(&source);
}

std::uint16_t RecorderLoop::add_channel(const recording::RosSchema& schema, const std::string& topic) {
  return channel(writer_, schema, topic);
}

void RecorderLoop::record_imu() {
  sim::SimImu* imu = sensors_.imu();
  if (!imu) return;
  const double gv = std::pow(imu->spec().gyro_noise_density, 2) * imu->spec().rate_hz;
  const double av = std::pow(imu->spec().accel_noise_density, 2) * imu->spec().rate_hz;
  hal::ImuSample s;
  auto next = [&] { return imu_source_ ? imu_source_->try_pop(s) : imu->read(s) == hal::Status::Ok; };
  while (next()) {
    rec::encode_imu(buf_, s, "imu_link", gv, av);
    write(imu_, s.timestamp_ns);
  }
}

void RecorderLoop::record_tof() {
  sim::SimTof* tof = sensors_.tof();
  if (!tof) return;
  hal::TofPool::Lease lease;
  while (next_frame(tof_source_, *tof, lease)) {
    const hal::TofFrame& f = lease.meta();
    rec::encode_image(buf_, f.timestamp_ns, "tof_optical", f.depth_m.width, f.depth_m.height, "32FC1", f.depth_m.stride_bytes, f.depth_m.data);
    write(tof_depth_, f.timestamp_ns);
    rec::encode_image(buf_, f.timestamp_ns, "tof_optical", f.amplitude.width, f.amplitude.height, "16UC1", f.amplitude.stride_bytes, f.amplitude.data);
    write(tof_amp_, f.timestamp_ns);
  }
  record_poses(tof->truth_out(), tof_pose_);
}

void RecorderLoop::record_inputs(const ControlSnapshot& snap) {
  if (!snap.inputs_present) return;
  const rec::SafetyInputsReading r{snap.timestamp_ns, snap.inputs_read_ok, snap.inputs};
  const rec::SafetyInputsReading& l = last_inputs_;
  // Only a change: a replay holds the last reading until the next one, as the lines hold their level.
  if (inputs_written_ && r.read_ok == l.read_ok && r.inputs.estop_pressed == l.inputs.estop_pressed &&
      r.inputs.enable_switch == l.inputs.enable_switch && r.inputs.reset_button == l.inputs.reset_button)
    return;
  inputs_written_ = true;
  last_inputs_ = r;
  rec::encode_safety_inputs(buf_, r);
  write(inputs_ch_, r.stamp_ns);
}

void RecorderLoop::step(hal::timestamp_ns now) noexcept {
  try {
    if (!calibration_written_) record_calibration(now);
    record_camera(sensors_.mono(), mono_source_, mono_, mono_pose_, "mono_camera_optical");
    record_camera(sensors_.forward(), forward_source_, fwd_, fwd_pose_, "forward_camera_optical");
    record_stereo();
    record_tof();
    record_imu();
    for (RecordSource* s : sources_) s->drain(*this);
    hal::WheelState ws;
    while (wheels_.try_pop(ws)) {
      rec::encode_joint_state(buf_, ws.timestamp_ns, wheel_names_, ws.position_rad, ws.velocity_radps, 2);
      write(wheels_ch_, ws.timestamp_ns);
    }
    ControlSnapshot snap;
    while (snapshots_.try_pop(snap)) {
      const double lin[3] = {snap.odom_linear_mps, 0, 0}, ang[3] = {0, 0, snap.odom_angular_radps};
      const double s2 = snap.odom_position_sigma_m * snap.odom_position_sigma_m;
      const double cov[9] = {s2, 0, 0, 0, s2, 0, 0, 0, 1e-2};
      rec::encode_odometry(buf_, snap.timestamp_ns, "odom", "base_link",
                           rec::planar_pose(snap.odom_pose.x_m, snap.odom_pose.y_m, snap.odom_pose.yaw_rad), lin, ang, cov);
      write(odom_, snap.timestamp_ns);
      record_inputs(snap);
    }
    sim::GroundTruth gt;
    if (truth_.read(gt)) {
      const double lin[3] = {gt.linear_mps, 0, 0}, ang[3] = {0, 0, gt.angular_radps};
      const double zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      rec::encode_odometry(buf_, now, "world", "base_link", rec::planar_pose(gt.pose.x_m, gt.pose.y_m, gt.pose.yaw_rad), lin, ang, zero);
      write(gt_odom_, now);
    }
    const double t = sensors_.context().scenario_time_s(now);
    for (std::size_t i = 0; i < people_ch_.size(); ++i) {
      const sim::PersonState p = sensors_.actors().person(i, t);
      const double lin[3] = {p.vx_mps, p.vy_mps, 0}, ang[3] = {0, 0, 0};
      const double zero[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      rec::encode_odometry(buf_, now, "world", "person", rec::planar_pose(p.x_m, p.y_m, p.yaw_rad), lin, ang, zero);
      write(people_ch_[i], now);
    }
    for (std::size_t i = 0; i < arm_ch_.size() && !sensors_.mono(); ++i) {
      const sim::ArmState a = sensors_.actors().arm(i, t);
      std::vector<std::string> names(arm_joint_names_.begin(), arm_joint_names_.begin() + a.joints);
      rec::encode_joint_state(buf_, now, names, a.joint_rad.data(), nullptr, static_cast<std::size_t>(a.joints));
      write(arm_ch_[i], now);
    }
  } catch (const std::exception&) {
    ++write_errors_;  // out of memory while recording: count it, keep the robot running
  }
}

std::string RecorderLoop::finish(hal::timestamp_ns now) {
  step(now);
  return writer_.close();
}

}  // namespace robot::app
