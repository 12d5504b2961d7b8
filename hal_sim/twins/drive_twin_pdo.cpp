// The drive twin's PDOs (CiA 301), only while operational: RPDOs write their mapped objects (at
// once for event-driven ones, at the next SYNC for synchronous ones; a frame shorter than its
// mapping is dropped with EMCY 0x8210, a longer one used with EMCY 0x8220); TPDOs go out by their
// transmission type: 0 on a SYNC when their data changed, 1-240 on every n-th SYNC, 254/255 when
// their data change (no sooner than the inhibit time after the last) and when the event timer
// expires. TPDOs are sampled at the end of the step, after the motor moved.
#include <cstring>

#include "hal_sim/twins/cia402_drive_twin.hpp"

namespace robot::sim {

namespace {
std::uint8_t mapped_bytes(const drive_twin::Pdo& pdo) {
  int bits = 0;
  for (std::uint8_t i = 0; i < pdo.count; ++i) bits += static_cast<int>(pdo.map[i] & 0xFF);
  return static_cast<std::uint8_t>(bits / 8);
}
}  // namespace

std::uint8_t Cia402DriveTwin::tpdo_payload(const Node& n, const Pdo& pdo, std::uint8_t* data) const {
  std::uint8_t at = 0;
  for (std::uint8_t i = 0; i < pdo.count; ++i) {
    std::uint32_t v = 0;
    std::uint8_t size = 0;
    read_object(n, static_cast<std::uint16_t>(pdo.map[i] >> 16), static_cast<std::uint8_t>(pdo.map[i] >> 8), v, size);
    const std::uint8_t bytes = static_cast<std::uint8_t>((pdo.map[i] & 0xFF) / 8);
    std::memcpy(data + at, &v, bytes);  // little endian, as CANopen sends
    at = static_cast<std::uint8_t>(at + bytes);
  }
  return at;
}

void Cia402DriveTwin::on_sync(Node& n, hal::timestamp_ns now) {
  for (Pdo& t : n.tpdo) {
    if (!t.valid()) continue;
    if (t.transmission == 0) {
      std::uint8_t now_data[8] = {};
      const std::uint8_t len = tpdo_payload(n, t, now_data);
      t.due = t.due || !t.sent_once || len != t.last_len || std::memcmp(now_data, t.last, len) != 0;
    } else if (t.transmission <= 240 && ++t.syncs >= t.transmission) {
      t.due = true;
      t.syncs = 0;
    }
  }
  for (Pdo& r : n.rpdo) {
    if (r.valid() && r.rx_pending && r.transmission <= 240) {
      r.rx_pending = false;
      apply_rpdo(n, r, r.rx, now);
    }
  }
}

void Cia402DriveTwin::on_rpdo(Node& n, Pdo& pdo, const std::uint8_t* d, std::uint8_t dlc, hal::timestamp_ns now) {
  const std::uint8_t need = mapped_bytes(pdo);
  if (dlc < need) {
    if (!pdo.length_error) emcy(n, 0x8210, static_cast<std::uint8_t>(n.error_register | 0x10));  // PDO not processed: length
    pdo.length_error = true;
    return;
  }
  if (dlc > need && !pdo.length_error) emcy(n, 0x8220, static_cast<std::uint8_t>(n.error_register | 0x10));  // PDO length exceeded
  pdo.length_error = dlc != need;
  pdo.last_rx = now;
  if (pdo.transmission <= 240) {  // synchronous: acted on at the next SYNC
    std::memcpy(pdo.rx, d, need);
    pdo.rx_len = need;
    pdo.rx_pending = true;
    return;
  }
  apply_rpdo(n, pdo, d, now);
}

void Cia402DriveTwin::apply_rpdo(Node& n, const Pdo& pdo, const std::uint8_t* d, hal::timestamp_ns now) {
  std::uint8_t at = 0;
  for (std::uint8_t i = 0; i < pdo.count; ++i) {
    const std::uint8_t bytes = static_cast<std::uint8_t>((pdo.map[i] & 0xFF) / 8);
    std::uint32_t v = 0;
    std::memcpy(&v, d + at, bytes);
    write_object(n, static_cast<std::uint16_t>(pdo.map[i] >> 16), static_cast<std::uint8_t>(pdo.map[i] >> 8), v, now);
    at = static_cast<std::uint8_t>(at + bytes);
  }
}

void Cia402DriveTwin::send_due_tpdos(Node& n, hal::timestamp_ns now) {
  for (Pdo& t : n.tpdo) {
    if (!t.valid() || t.count == 0) {
      t.due = false;
      continue;
    }
    std::uint8_t data[8] = {};
    const std::uint8_t len = tpdo_payload(n, t, data);
    if (t.transmission >= 254) {
      const bool changed = !t.sent_once || len != t.last_len || std::memcmp(data, t.last, len) != 0;
      const bool inhibited = t.last_sent >= 0 && now - t.last_sent < static_cast<hal::timestamp_ns>(t.inhibit_100us) * 100'000;
      const bool timer = t.event_ms != 0 && t.last_sent >= 0 && now - t.last_sent >= static_cast<hal::timestamp_ns>(t.event_ms) * hal::kNsPerMs;
      t.due = (changed && !inhibited) || timer;
    }
    if (!t.due) continue;
    t.due = false;
    send(t.cob_id & 0x7FFu, data, len);
    std::memcpy(t.last, data, len);
    t.last_len = len;
    t.last_sent = now;
    t.sent_once = true;
  }
}

}  // namespace robot::sim
