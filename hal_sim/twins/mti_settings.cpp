#include "hal_sim/twins/mti_settings.hpp"

#include "drivers/xsens/xbus.hpp"

namespace robot::sim {

namespace {
enum : std::uint8_t {
  kSetBaudrate = 0x18, kSetSyncSettings = 0x2C, kSetOptionFlags = 0x48, kSetUtcTime = 0x60, kSetFilterProfile = 0x64,
  kSetGravityMagnitude = 0x66, kSetLatLonAlt = 0x6E, kSetHeading = 0x82, kSetLocationId = 0x84, kSetExtOutputMode = 0x86,
  kSetStringOutputType = 0x8E, kSetErrorMode = 0xDA, kSetTransmitDelay = 0xDC, kSetAlignmentRotation = 0xEC,
  kSetProcessingFlags = 0x20,
};

struct Setting {
  std::uint8_t mid;
  std::uint8_t size;  // 0: a list of whole records of `record` bytes (SetSyncSettings)
  std::uint8_t record;
  bool mti300, legacy;
  std::vector<std::uint8_t> factory;
};

// Sizes and defaults from the MT Low-Level Communication Protocol documents of both generations
// (baud rate ID 0x80 = 921k6, the rate robot files use; error mode 1; filter profile 39
// "general" on the MTi-300; XKF scenario 2 on the 2008 MTi).
const std::vector<Setting>& table() {
  static const std::vector<Setting> t = {
      {kSetBaudrate, 1, 0, true, true, {0x80}},
      {kSetErrorMode, 2, 0, true, true, {0x00, 0x01}},
      {kSetLocationId, 2, 0, true, true, {0x00, 0x00}},
      {kSetTransmitDelay, 2, 0, true, true, {0x00, 0x00}},
      {kSetFilterProfile, 2, 0, true, true, {0x00, 0x27}},
      {kSetStringOutputType, 2, 0, true, false, {0x00, 0x00}},
      {kSetExtOutputMode, 2, 0, true, false, {0x00, 0x00}},
      {kSetOptionFlags, 4, 0, true, false, {0, 0, 0, 0}},
      {kSetGravityMagnitude, 4, 0, true, false, {0x41, 0x1C, 0xF5, 0xC3}},  // 9.81 as float32
      {kSetLatLonAlt, 24, 0, true, false, std::vector<std::uint8_t>(24, 0)},
      {kSetUtcTime, 12, 0, true, false, std::vector<std::uint8_t>(12, 0)},
      {kSetSyncSettings, 0, 12, true, false, {}},
      {kSetAlignmentRotation, 17, 0, true, false, {}},  // two quaternions, selected by the first byte
      {kSetHeading, 4, 0, false, true, {0, 0, 0, 0}},
      {kSetProcessingFlags, 1, 0, false, true, {0x01}},
  };
  return t;
}

const Setting* find(std::uint8_t mid, MtiGeneration g) {
  for (const Setting& s : table())
    if (s.mid == mid && (g == MtiGeneration::Mti300 ? s.mti300 : s.legacy)) return &s;
  return nullptr;
}

bool baud_id_valid(std::uint8_t id, MtiGeneration g) {
  if (id == 0x80) return true;
  if (id <= 0x09) return true;
  return g == MtiGeneration::Mti300 && id == 0x0B;  // 4800, not on the 2008 MTi
}

MtiReply ack(std::uint8_t mid, std::vector<std::uint8_t> d = {}) { return {static_cast<std::uint8_t>(mid + 1), 0, std::move(d)}; }
MtiReply error(std::uint8_t code) { return {drivers::xsens::kError, code, {code}}; }

// Alignment rotations: RotSensor (0) and RotLocal (1), identity quaternions as float32.
const std::vector<std::uint8_t> kIdentityQuaternion = {0x3F, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
}  // namespace

MtiSettings::MtiSettings(MtiGeneration g) : gen_(g) { restore_defaults(); }

void MtiSettings::restore_defaults() {
  values_.clear();
  for (const Setting& s : table())
    if (find(s.mid, gen_) == &s) values_[s.mid] = s.factory;
  if (gen_ == MtiGeneration::Legacy2008) values_[kSetFilterProfile] = {0x00, 0x02};
  // SetAlignmentRotation holds two values, selected by its first byte: kept under private keys.
  if (gen_ == MtiGeneration::Mti300)
    for (std::uint8_t p = 0; p < 2; ++p) {
      std::vector<std::uint8_t> v = {p};
      v.insert(v.end(), kIdentityQuaternion.begin(), kIdentityQuaternion.end());
      values_[static_cast<std::uint8_t>(0xF0 | p)] = v;
    }
}

bool MtiSettings::handles(std::uint8_t mid) const { return find(mid, gen_) != nullptr; }

MtiReply MtiSettings::handle(std::uint8_t mid, const std::uint8_t* d, std::size_t len) {
  const Setting* s = find(mid, gen_);
  if (!s) return error(kMtiErrInvalidMessage);
  if (mid == kSetAlignmentRotation) {  // request: the parameter byte; set: parameter + quaternion
    if ((len != 1 && len != 17) || d[0] > 1) return error(kMtiErrInvalidParameter);
    auto& v = values_[static_cast<std::uint8_t>(0xF0 | d[0])];
    if (len == 1) return ack(mid, v);
    v.assign(d, d + len);
    return ack(mid);
  }
  if (mid == kSetOptionFlags && len == 8) {  // set flags, clear flags: the ack carries the result
    auto& v = values_[mid];
    for (int i = 0; i < 4; ++i) v[i] = static_cast<std::uint8_t>((v[i] | d[i]) & ~d[4 + i]);
    return ack(mid, v);
  }
  if (len == 0) return ack(mid, values_[mid]);  // the request form: current value, nothing changed
  const bool size_ok = s->size ? len == s->size : len % s->record == 0;
  if (!size_ok) return error(kMtiErrInvalidParameter);
  if (mid == kSetBaudrate && !baud_id_valid(d[0], gen_)) return error(kMtiErrBaudrate);
  if (mid == kSetErrorMode && (d[0] != 0 || d[1] > 3)) return error(kMtiErrInvalidParameter);
  if (mid == kSetFilterProfile && gen_ == MtiGeneration::Mti300 && (d[1] < 39 || d[1] > 43))
    return error(kMtiErrFilterProfile);  // general, high_mag_dep, dynamic, low_mag_dep, vru_general
  values_[mid].assign(d, d + len);
  return ack(mid);
}

}  // namespace robot::sim
