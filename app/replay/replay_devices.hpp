#pragma once
// A recording's sensors as HAL devices: each read() hands out what was recorded up to the replay
// clock's now, in time order, exactly once — as the device delivered it when the run was live.
// Nothing is allocated after configure(): ToF frames are decoded from the mapped file into the
// device's own pool.
#include <span>
#include <vector>

#include "app/replay/replay_recording.hpp"
#include "drivers/hal/camera_devices.hpp"
#include "drivers/hal/clock.hpp"
#include "drivers/hal/counters.hpp"
#include "drivers/hal/device_base.hpp"

namespace robot::app {

class ReplayImuDevice final : public hal::DeviceBase<hal::ImuDevice> {
 public:
  ReplayImuDevice(const std::vector<hal::ImuSample>& samples, const hal::Clock& clock) : samples_(samples), clock_(clock) {}
  const char* name() const noexcept override { return "replay_imu"; }
  hal::Status configure() noexcept override { return configured(); }
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::ImuSample& out) noexcept override;

 private:
  const std::vector<hal::ImuSample>& samples_;
  const hal::Clock& clock_;
  std::size_t next_ = 0;
  hal::CounterSet<1> counters_{{"samples"}};
};

// The safety inputs as the control loop read them: each read() hands out the last recorded change
// whose time has come (the lines hold their level between changes; before the first, its level);
// a recorded failed read fails again. The motor-enable output goes nowhere and is counted.
class ReplayDigitalInputs final : public hal::DeviceBase<hal::DigitalInputDevice> {
 public:
  ReplayDigitalInputs(const std::vector<RecordedInputs>& changes, const hal::Clock& clock) : changes_(changes), clock_(clock) {}
  const char* name() const noexcept override { return "replay_inputs"; }
  hal::Status configure() noexcept override { return configured(); }
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::DigitalInputs& out) noexcept override;
  hal::Status set_motor_enable(bool) noexcept override {
    counters_.increment(1);
    return active() ? hal::Status::Ok : hal::Status::NotConfigured;
  }

 private:
  const std::vector<RecordedInputs>& changes_;
  const hal::Clock& clock_;
  std::size_t next_ = 0;  // the first change not yet in force
  hal::CounterSet<2> counters_{{"changes", "motor_enable_writes"}};
};

class ReplayTofDevice final : public hal::DeviceBase<hal::TofDevice> {
 public:
  // modulation_hz: the camera's (not in the recording; from the robot file the run used).
  ReplayTofDevice(const ReplayRecording& recording, const hal::Clock& clock, double modulation_hz)
      : frames_(recording.tof_frames()), cal_(recording.tof_calibration()), clock_(clock), modulation_hz_(modulation_hz) {}
  const char* name() const noexcept override { return "replay_tof"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::TofPool::Lease& out) noexcept override;

 private:
  bool decode(const RecordedTofFrame& f, hal::TofPool::Lease& slot) noexcept;

  const std::vector<RecordedTofFrame>& frames_;
  const RecordedCalibration& cal_;
  const hal::Clock& clock_;
  double modulation_hz_;
  hal::TofPool pool_;
  std::size_t next_ = 0;
  std::uint32_t sequence_ = 0;
  hal::CounterSet<3> counters_{{"frames", "malformed", "dropped"}};
};

// A recorded grey camera (mono8 frames of one size); frames of another size or encoding are
// counted as malformed and skipped.
class ReplayCameraDevice final : public hal::DeviceBase<hal::CameraDevice> {
 public:
  ReplayCameraDevice(const char* name, const std::vector<RecordedImage>& frames, int width, int height, const hal::Clock& clock)
      : name_(name), frames_(frames), width_(width), height_(height), clock_(clock) {}
  const char* name() const noexcept override { return name_; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::ImagePool::Lease& out) noexcept override;

 private:
  const char* name_;
  const std::vector<RecordedImage>& frames_;
  int width_, height_;
  const hal::Clock& clock_;
  hal::ImagePool pool_;
  std::size_t next_ = 0;
  std::uint32_t sequence_ = 0;
  hal::CounterSet<3> counters_{{"frames", "malformed", "dropped"}};
};

// A recorded stereo head: left and right mono8 images of one size, one exposure.
class ReplayStereoDevice final : public hal::DeviceBase<hal::StereoCameraDevice> {
 public:
  ReplayStereoDevice(const std::vector<RecordedStereoFrame>& frames, int width, int height, const hal::Clock& clock)
      : frames_(frames), width_(width), height_(height), clock_(clock) {}
  const char* name() const noexcept override { return "replay_stereo_camera"; }
  hal::Status configure() noexcept override;
  std::span<const hal::NamedCounter> counters() const noexcept override { return counters_.all(); }
  hal::Status read(hal::StereoPool::Lease& out) noexcept override;

 private:
  const std::vector<RecordedStereoFrame>& frames_;
  int width_, height_;
  const hal::Clock& clock_;
  hal::StereoPool pool_;
  std::size_t next_ = 0;
  std::uint32_t sequence_ = 0;
  hal::CounterSet<3> counters_{{"frames", "malformed", "dropped"}};
};

}  // namespace robot::app
