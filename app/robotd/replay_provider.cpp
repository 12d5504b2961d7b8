#include "app/robotd/replay_provider.hpp"

#include <cmath>

namespace robot::app {

namespace {
render::CameraIntrinsics intrinsics_of(const recording::CameraInfo& info) {
  render::CameraIntrinsics k;
  k.width = static_cast<int>(info.width);
  k.height = static_cast<int>(info.height);
  k.fx = info.fx;
  k.fy = info.fy;
  k.cx = info.cx;
  k.cy = info.cy;
  k.k1 = info.d[0];
  k.k2 = info.d[1];
  k.p1 = info.d[2];
  k.p2 = info.d[3];
  k.k3 = info.d[4];
  return k;
}

// Publishes each recorded ground-truth pose once its time has come, with the distance travelled
// integrated from the poses (the recording does not carry it).
class ReplayTruthLoop final : public runtime::LoopBody {
 public:
  ReplayTruthLoop(const std::vector<TruthPose>& truth, hal::Mailbox<sim::GroundTruth>& out, hal::Mailbox<sim::GroundTruth>& out2)
      : truth_(truth), out_(out), out2_(out2) {}
  void step(hal::timestamp_ns now) noexcept override {
    bool any = false;
    while (next_ < truth_.size() && truth_[next_].timestamp_ns <= now) {
      const TruthPose& t = truth_[next_++];
      if (gt_.timestamp_ns != 0 || next_ > 1) gt_.distance_m += std::hypot(t.x_m - gt_.pose.x_m, t.y_m - gt_.pose.y_m);
      gt_.timestamp_ns = t.timestamp_ns;
      gt_.pose = {t.x_m, t.y_m, t.yaw_rad};
      gt_.linear_mps = t.linear_mps;
      gt_.angular_radps = t.angular_radps;
      any = true;
    }
    if (any) {
      out_.publish(gt_);
      out2_.publish(gt_);
    }
  }

 private:
  const std::vector<TruthPose>& truth_;
  hal::Mailbox<sim::GroundTruth>& out_;
  hal::Mailbox<sim::GroundTruth>& out2_;
  sim::GroundTruth gt_{};
  std::size_t next_ = 0;
};
}  // namespace

ReplayProvider::ReplayProvider(const ReplayRecording& recording, const RobotConfig& cfg, const hal::Clock& clock)
    : recording_(recording), cfg_(cfg), base_(recording.log().wheels, clock) {
  if (!recording.log().imu.empty()) imu_ = std::make_unique<ReplayImuDevice>(recording.log().imu, clock);
  if (!recording.log().inputs.empty()) inputs_ = std::make_unique<ReplayDigitalInputs>(recording.log().inputs, clock);
  if (!recording.tof_frames().empty()) tof_ = std::make_unique<ReplayTofDevice>(recording, clock, cfg.sensors.tof.modulation_hz);
  // A simulated run's cameras are the robot file's (what the live pipelines used); another run's
  // mono camera is sized by its recorded camera_info.
  const bool same_robot = recording.has_run_info() && recording.run_info().simulated;
  if (!recording.mono_frames().empty()) {
    const RecordedCalibration& mc = recording.mono_calibration();
    const int w = same_robot || !mc.have ? cfg.sensors.mono.width : static_cast<int>(mc.info.width);
    const int h = same_robot || !mc.have ? cfg.sensors.mono.height : static_cast<int>(mc.info.height);
    mono_ = std::make_unique<ReplayCameraDevice>("replay_mono_camera", recording.mono_frames(), w, h, clock);
  }
  if (!recording.forward_frames().empty())
    forward_ = std::make_unique<ReplayCameraDevice>("replay_forward_camera", recording.forward_frames(), cfg.sensors.forward.width,
                                                    cfg.sensors.forward.height, clock);
  if (!recording.stereo_frames().empty())
    stereo_ = std::make_unique<ReplayStereoDevice>(recording.stereo_frames(), cfg.sensors.stereo.width, cfg.sensors.stereo.height, clock);
  truth_loop_ = std::make_unique<ReplayTruthLoop>(recording.log().truth, truth_, recorder_truth_);
}

void ReplayProvider::fill(DeviceSet& d) {
  const bool same_robot = recording_.has_run_info() && recording_.run_info().simulated;
  d.base = &base_;
  d.inputs = inputs_.get();
  d.imu = {};
  if (imu_) {
    d.imu.device = imu_.get();
    d.imu.rate_hz = cfg_.sensors.imu.rate_hz;
    d.imu.base_to_imu = same_robot || !recording_.has_imu_mount() ? cfg_.sensors.imu.mount.base_to_link() : recording_.base_to_imu();
  }
  d.tof = {};
  if (tof_) {
    const sim::TofSpec& spec = cfg_.sensors.tof;
    const RecordedCalibration& rec = recording_.tof_calibration();
    d.tof.device = tof_.get();
    d.tof.rate_hz = spec.rate_hz;
    if (same_robot) {
      d.tof.calibration = {spec.intrinsics(), spec.mount.base_to_optical()};
    } else {
      d.tof.calibration = {intrinsics_of(rec.info), rec.base_to_optical};
    }
  }
  d.mono = {};
  if (mono_) {
    const RecordedCalibration& mc = recording_.mono_calibration();
    d.mono.device = mono_.get();
    d.mono.rate_hz = cfg_.sensors.mono.rate_hz;
    d.mono.calibration = {cfg_.sensors.mono.intrinsics(), cfg_.sensors.mono.mount.base_to_optical()};
    if (!same_robot && mc.have) d.mono.calibration = {intrinsics_of(mc.info), mc.base_to_optical};
  }
  d.forward = {};
  if (forward_) {
    d.forward.device = forward_.get();
    d.forward.rate_hz = cfg_.sensors.forward.rate_hz;
    d.forward.calibration = {cfg_.sensors.forward.intrinsics(), cfg_.sensors.forward.mount.base_to_optical()};
  }
  d.stereo = {};
  if (stereo_) {
    // No stereo calibration channel is recorded: the head is the robot file's (for a simulated
    // run, exactly what the live pipeline used).
    const sim::StereoSpec& st = cfg_.sensors.stereo;
    d.stereo = {stereo_.get(), {render::CameraIntrinsics::from_hfov(st.width, st.height, st.hfov_rad), st.mount.base_to_optical()},
                st.baseline_m, st.rate_hz};
  }
}

std::string ReplayProvider::start() {
  base_.configure();
  base_.activate();
  for (hal::Device* dev : {static_cast<hal::Device*>(inputs_.get()), static_cast<hal::Device*>(imu_.get()), static_cast<hal::Device*>(tof_.get()),
                           static_cast<hal::Device*>(mono_.get()), static_cast<hal::Device*>(forward_.get()),
                           static_cast<hal::Device*>(stereo_.get())}) {
    if (!dev) continue;
    if (dev->configure() != hal::Status::Ok || dev->activate() != hal::Status::Ok)
      return std::string(dev->name()) + ": cannot start on " + recording_.path() + " (its calibration channel is missing or malformed)";
  }
  return {};
}

std::string replay_missing_channel(const ReplayRecording& recording, const RobotConfig& cfg) {
  // The ToF odometry ran live when the robot had a ToF camera and an IMU: replayed, it needs them.
  if (cfg.tof_odometry && cfg.sensors.tof.enabled && cfg.sensors.imu.enabled) {
    for (const char* topic : {"/tof/depth", "/tof/amplitude", "/tof/camera_info", "/imu"})
      if (!recording.has_topic(topic))
        return std::string("the tof_odometry pipeline needs ") + topic + ", which " + recording.path() + " does not have";
  }
  // The camera pipelines: each needs its camera's images.
  const struct {
    bool runs;
    const char* pipeline;
    std::vector<const char*> topics;
  } needs[] = {
      {cfg.scene_reconstruction && cfg.sensors.mono.enabled, "scene_reconstruction", {"/camera/mono/image"}},
      {cfg.arm_tracking && cfg.sensors.mono.enabled, "arm_tracking", {"/camera/mono/image"}},
      {cfg.person_following && cfg.sensors.stereo.enabled, "person_following", {"/stereo/left/image", "/stereo/right/image"}},
      {!cfg.teach_map_dir.empty() || !cfg.repeat_map_dir.empty(), "teach_repeat", {"/camera/forward/image"}},
  };
  for (const auto& n : needs)
    if (n.runs)
      for (const char* topic : n.topics)
        if (!recording.has_topic(topic))
          return std::string("the ") + n.pipeline + " pipeline needs " + topic + ", which " + recording.path() + " does not have";
  return {};
}

}  // namespace robot::app
