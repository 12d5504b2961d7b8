#pragma once
// The SDO set-up of both wheel drives, run step by step in lockstep (one request per drive at a
// time, non-blocking): check the identity (0x1018) against the robot file, select profile
// velocity mode and read it back (0x6061), write the fail-safe objects, switch off the PDOs robotd
// does not use (a drive may ship with all of them on), and map RPDO1 / TPDO1 / TPDO2 by the CiA 301
// procedure. COB-IDs are read first and written back with the drive's own flags (bit 30, "no
// RTR", which a drive without remote requests insists on). The whole sequence runs again after a
// refused write, a timeout or a node's reboot.
#include <cstdint>

#include "drivers/canopen/sdo_client.hpp"
#include "drivers/canopen/wheel_drive_params.hpp"
#include "drivers/hal/time.hpp"

namespace robot::drivers::canopen {

class DriveSetup {
 public:
  enum class Result : std::uint8_t { Busy, Done, SdoFailed, ModeNotTaken, WrongDevice };

  DriveSetup(const WheelDriveParams& p, SdoClient& left, SdoClient& right);
  void start() noexcept;  // from the first step
  // Polls the requests in flight and sends the next ones; Busy until the sequence ends.
  Result step(hal::timestamp_ns now) noexcept;

  int steps() const { return count_; }
  std::uint32_t abort_code() const { return abort_; }  // of the last SdoFailed (0: a timeout)
  // After WrongDevice: which node, and a sentence naming both identities.
  const char* refusal() const { return refusal_; }

 private:
  enum class Kind : std::uint8_t { Write, Identity, ReadFlags, Disable, Verify };
  struct Step {
    Kind kind;
    std::uint16_t index;
    std::uint8_t sub;
    std::uint32_t value;  // to write, or expected
    std::uint8_t size;
    bool cob_id;  // value + node ID, with the flags read by the ReadFlags step before it
  };
  struct PerDrive {
    SdoClient* sdo;
    std::uint8_t node;
    const char* name;
    std::uint32_t flags = 0;  // the COB-ID read last
    std::uint32_t vendor = 0, product = 0;
    bool sent = false;
  };
  void build(const WheelDriveParams& p) noexcept;
  bool issue(PerDrive& d, const Step& s, hal::timestamp_ns now) noexcept;
  Result finish(PerDrive& d, const Step& s) noexcept;  // Busy: fine, go on

  Step steps_[64] = {};
  int count_ = 0;
  int at_ = 0;
  bool in_flight_ = false;
  hal::timestamp_ns verify_until_ = -1;
  double mode_timeout_s_;
  std::uint32_t vendor_id_, product_code_;
  PerDrive drives_[2];
  std::uint32_t abort_ = 0;
  char refusal_[256] = {};
};

}  // namespace robot::drivers::canopen
