#include "app/robotd/camera_drivers.hpp"

#include <dlfcn.h>
#include <time.h>

#include <stdexcept>

#include "app/robotd/camera_plugin.hpp"
#include "app/robotd/sim_sensor_suite.hpp"
#include "drivers/sr3000/sr3000_camera.hpp"
#include "drivers/v4l2/v4l2_camera.hpp"
#include "drivers/v4l2/v4l2_io.hpp"
#include "hal_sim/mesasr_fake/fake_mesasr_binding.hpp"

namespace robot::app {

// hal_sim's fake libmesasr.so with the simulated SR3000 plugged into it (HIL only).
struct CameraDrivers::HilTof {
  std::string path;
  void* library = nullptr;
  mesasr_fake_plug_t plug = nullptr;
  mesasr_fake_set_scenario_start_t set_scenario_start = nullptr;
  sim::FakeMesaCamera camera;
  hal::Mailbox<sim::GroundTruth>* truth = nullptr;
  sim::GroundTruth last{};

  // On the driver's acquisition thread, inside SR_Acquire: the newest truth (one reader).
  static void truth_at(void* user, hal::timestamp_ns, sim::GroundTruth* out) {
    auto* h = static_cast<HilTof*>(user);
    h->truth->read(h->last);
    *out = h->last;
  }
  static void scenario_started(void* user, hal::timestamp_ns start) {
    auto* h = static_cast<HilTof*>(user);
    if (h->set_scenario_start) h->set_scenario_start(start);
  }
};

namespace {

[[noreturn]] void refuse(SensorRole role, const std::string& driver, const std::string& why) {
  throw std::runtime_error(std::string("sensors.") + role_key(role) + ".driver " + driver + ": " + why);
}

}  // namespace

CameraDrivers::CameraDrivers(const RobotConfig& cfg, sim::SimWorld& world, const hal::Clock& clock) : cfg_(cfg), clock_(clock) {
  const SensorDrivers& d = cfg.drivers.sensors;
  const sim::SensorSpecs& s = cfg.sensors;
  if (s.mono.enabled && !d.mono.simulated()) mono_ = make_camera(SensorRole::Mono, s.mono);
  if (s.forward.enabled && !d.forward.simulated()) forward_ = make_camera(SensorRole::Forward, s.forward);
  if (s.stereo.enabled && !d.stereo.simulated()) {
    // The rectified pinhole is the role's own (what the pipelines are calibrated with).
    drivers::dc1394::Bumblebee2Params p = d.stereo.bumblebee2;
    const render::CameraIntrinsics k = render::CameraIntrinsics::from_hfov(s.stereo.width, s.stereo.height, s.stereo.hfov_rad);
    p.rectified = {s.stereo.width, s.stereo.height, k.fx, k.fy, k.cx, k.cy};
    p.camera.video.frame_rate_hz = s.stereo.rate_hz;
    p.device_id = s.stereo.device_id;
    std::string why;
    stereo_ = make_plugin_stereo_camera("dc1394", "bumblebee2", &p, clock, why);
    if (!stereo_) refuse(SensorRole::Stereo, "bumblebee2", why);
  }
  if (s.tof.enabled && !d.tof.simulated()) {
    drivers::sr3000::Sr3000Params p = d.tof.sr3000;
    const render::CameraIntrinsics k = s.tof.intrinsics();
    p.fx = k.fx;
    p.fy = k.fy;
    p.cx = k.cx;
    p.cy = k.cy;
    p.modulation_hz = s.tof.modulation_hz;
    p.device_id = s.tof.device_id;
    p.name = "sr3000";
    if (cfg.drivers.hil) {
      // The twin: hal_sim's fake library, loaded by the driver exactly as Mesa's would be.
      if (p.library.find('/') == std::string::npos) p.library = robotd_library_dir("fake_mesasr") + "/" + p.library;
      hil_tof_ = std::make_unique<HilTof>();
      hil_tof_->path = p.library;
      hil_tof_->truth = &world.add_truth_subscriber();
      hil_tof_->camera.spec = s.tof;
      hil_tof_->camera.clock = &clock;
      hil_tof_->camera.truth_at = &HilTof::truth_at;
      hil_tof_->camera.user = hil_tof_.get();
    }
    tof_ = std::make_unique<drivers::sr3000::Sr3000Camera>(p, clock);
  }
}

CameraDrivers::~CameraDrivers() {
  stop();
  if (hil_tof_ && hil_tof_->plug) hil_tof_->plug(nullptr);
}

std::unique_ptr<hal::CameraDevice> CameraDrivers::make_camera(SensorRole role, const sim::CameraSpec& spec) {
  const SensorDriver& d = cfg_.drivers.sensors.of(role);
  std::string why;
  std::unique_ptr<hal::CameraDevice> dev;
  if (d.driver == "aravis") {
    drivers::aravis::AravisParams p = d.aravis;
    p.width = spec.width;
    p.height = spec.height;
    p.frame_rate_hz = spec.rate_hz;
    p.device_id = spec.device_id;
    dev = make_plugin_camera("aravis", "aravis", &p, clock_, why);
  } else if (d.driver == "dc1394") {
    drivers::dc1394::Dc1394Params p = d.dc1394;
    p.video.width = spec.width;
    p.video.height = spec.height;
    p.video.frame_rate_hz = spec.rate_hz;
    p.device_id = spec.device_id;
    dev = make_plugin_camera("dc1394", "dc1394", &p, clock_, why);
  } else if (d.driver == "v4l2") {
    drivers::v4l2::V4l2Params p = d.v4l2;
    p.width = spec.width;
    p.height = spec.height;
    p.frame_rate_hz = spec.rate_hz;
    p.device_id = spec.device_id;
    if (!v4l2_io_) v4l2_io_ = std::make_unique<drivers::v4l2::SystemV4l2Io>();
    auto cam = std::make_unique<drivers::v4l2::V4l2Camera>(p, *v4l2_io_, clock_);
    v4l2_cameras_.push_back(cam.get());
    dev = std::move(cam);
  } else {
    why = "is not a camera driver";
  }
  if (!dev) refuse(role, d.driver, why);
  return dev;
}

void CameraDrivers::attach_simulation(SimSensorSuite& sim) {
  if (!hil_tof_) return;
  hil_tof_->camera.ctx = sim.context();
  sim.on_scenario_start(&HilTof::scenario_started, hil_tof_.get());
}

std::string CameraDrivers::plug_hil_tof() {
  HilTof& h = *hil_tof_;
  if (!h.camera.ctx.scene) return "tof: the HIL SR3000 twin has no simulated world to see";
  // The same path the driver opens: the loader then hands both the same instance.
  h.library = dlopen(h.path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h.library) {
    const char* e = dlerror();
    return "tof (sr3000, HIL): cannot load the fake Mesa library " + h.path + ": " + (e ? e : "unknown error");
  }
  h.plug = reinterpret_cast<mesasr_fake_plug_t>(dlsym(h.library, kMesasrFakePlugSymbol));
  h.set_scenario_start = reinterpret_cast<mesasr_fake_set_scenario_start_t>(dlsym(h.library, kMesasrFakeScenarioStartSymbol));
  if (!h.plug) return "tof (sr3000, HIL): " + h.path + " is not hal_sim's fake libmesasr.so (no " + kMesasrFakePlugSymbol + ")";
  h.plug(&h.camera);
  return {};
}

std::string CameraDrivers::start() {
  if (hil_tof_) {
    const std::string err = plug_hil_tof();
    if (!err.empty()) return err;
  }
  if (tof_) {
    hal::Status st = tof_->configure();
    if (st == hal::Status::Ok) st = tof_->activate();
    if (st != hal::Status::Ok)
      return "tof (sr3000): " + (tof_->error().empty() ? std::string(hal::to_string(st)) : tof_->error());
  }
  const std::pair<const char*, hal::Device*> devices[] = {{"mono_camera", mono_.get()}, {"forward_camera", forward_.get()},
                                                          {"stereo", stereo_.get()}};
  for (const auto& [role, dev] : devices) {
    if (!dev) continue;
    hal::Status st = dev->configure();
    if (st == hal::Status::Ok) st = dev->activate();
    if (st != hal::Status::Ok) return std::string(role) + " (" + dev->name() + "): " + hal::to_string(st);
  }
  if (!v4l2_cameras_.empty()) {
    // V4L2 cameras are polled here (the Aravis and IIDC drivers run threads of their own), at
    // normal priority: poll() blocks at most poll_timeout_ms, and a closed camera is retried.
    v4l2_stop_.store(false);
    v4l2_thread_ = std::thread([this] {
      while (!v4l2_stop_.load(std::memory_order_acquire)) {
        bool streaming = false;
        for (drivers::v4l2::V4l2Camera* c : v4l2_cameras_) {
          c->poll();
          streaming = streaming || c->machine_state() == drivers::v4l2::V4l2Camera::State::Streaming;
        }
        if (!streaming) {
          timespec ts{0, 20'000'000};
          nanosleep(&ts, nullptr);
        }
      }
    });
  }
  return {};
}

void CameraDrivers::stop() {
  v4l2_stop_.store(true);
  if (v4l2_thread_.joinable()) v4l2_thread_.join();
  hal::Device* devices[] = {mono_.get(), forward_.get(), stereo_.get(), tof_.get()};
  for (hal::Device* dev : devices)
    if (dev && dev->state() == hal::DeviceState::Active) dev->deactivate();
}

hal::TofDevice* CameraDrivers::tof() { return tof_.get(); }

std::vector<std::pair<const char*, const hal::Device*>> CameraDrivers::devices() const {
  std::vector<std::pair<const char*, const hal::Device*>> out;
  if (mono_) out.emplace_back("mono_camera", mono_.get());
  if (forward_) out.emplace_back("forward_camera", forward_.get());
  if (stereo_) out.emplace_back("stereo", stereo_.get());
  if (tof_) out.emplace_back("tof", tof_.get());
  return out;
}

}  // namespace robot::app
