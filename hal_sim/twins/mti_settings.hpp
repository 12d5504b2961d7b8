#pragma once
// The MTi's simple settings: one message ID both sets a value (with data) and, sent empty,
// requests it (the ack then carries the current value). Which settings exist, their sizes,
// defaults and valid values depend on the generation. Values live in the device's non-volatile
// memory: they survive power cycles; RestoreFactoryDef brings the defaults back.
#include <cstdint>
#include <map>
#include <vector>

#include "hal_sim/twins/mti_generation.hpp"

namespace robot::sim {

struct MtiReply {
  std::uint8_t mid = 0;  // ack MID, or kError with `error`
  std::uint8_t error = 0;
  std::vector<std::uint8_t> data;
};

class MtiSettings {
 public:
  explicit MtiSettings(MtiGeneration g);
  bool handles(std::uint8_t mid) const;
  // A Set/Req message for one of these settings (in config state).
  MtiReply handle(std::uint8_t mid, const std::uint8_t* data, std::size_t len);
  void restore_defaults();
  const std::vector<std::uint8_t>& value(std::uint8_t mid) const { return values_.at(mid); }

 private:
  MtiGeneration gen_;
  std::map<std::uint8_t, std::vector<std::uint8_t>> values_;
};

}  // namespace robot::sim
