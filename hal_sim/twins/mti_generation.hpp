#pragma once
// The two MTi generations the twin can be. Each answers the messages its own Xbus documentation
// lists and refuses (error 0x04, "message not valid or not implemented") what it does not know.
//   Mti300:    the MTi 100-series (4th generation, e.g. MTi-300-2A8G4, firmware 1.8.2): MTData2,
//              configured with SetOutputConfiguration; no legacy MTData mode.
//   Legacy2008: the MTi/MTx of the 2008 (3rd) generation (MTi-28A53G35): MTData, configured with
//              SetPeriod / SetOutputSkipFactor / SetOutputMode / SetOutputSettings.
#include <cstdint>

namespace robot::sim {

enum class MtiGeneration : std::uint8_t { Mti300, Legacy2008 };

// Error codes of the Error message (0x42) the twin gives.
constexpr std::uint8_t kMtiErrInvalidPeriod = 0x03;
constexpr std::uint8_t kMtiErrInvalidMessage = 0x04;
constexpr std::uint8_t kMtiErrBaudrate = 0x20;
constexpr std::uint8_t kMtiErrInvalidParameter = 0x21;
constexpr std::uint8_t kMtiErrFilterProfile = 0x31;

}  // namespace robot::sim
