// The debug-only call-order check on Data (see Data::stages). In Release
// (NDEBUG) every function here is an empty inline: no code, no cost.
#pragma once
#include "lindelta/model/data.hpp"

namespace lindelta::stage {

constexpr std::uint8_t bit(Stage s) noexcept { return static_cast<std::uint8_t>(s); }

#ifdef NDEBUG
inline void require(const Data&, Stage, const char*) noexcept {}
inline void reach(Data&, Stage) noexcept {}
inline void lose(Data&, Stage) noexcept {}
inline void reset(Data&) noexcept {}
#else
// Prints "lindelta: FUNCTION needs STAGE ... (Data holds: ...)" and aborts.
[[noreturn]] void missing(const Data& data, Stage s, const char* function) noexcept;
inline void require(const Data& data, Stage s, const char* function) noexcept {
  if (!(data.stages & bit(s))) missing(data, s, function);
}
inline void reach(Data& data, Stage s) noexcept { data.stages |= bit(s); }
inline void lose(Data& data, Stage s) noexcept { data.stages &= static_cast<std::uint8_t>(~bit(s)); }
inline void reset(Data& data) noexcept { data.stages = 0; }
#endif

}  // namespace lindelta::stage
