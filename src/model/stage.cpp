#include "stage.hpp"

#include <cstdio>
#include <cstdlib>

namespace lindelta::stage {

#ifndef NDEBUG
namespace {
const char* name(Stage s) noexcept {
  switch (s) {
    case Stage::Position: return "a position (inverse_kinematics or forward_kinematics)";
    case Stage::Jacobian: return "jacobian() at this position";
    case Stage::Velocity: return "velocity() at this position";
    case Stage::Acceleration: return "acceleration() at this velocity";
    case Stage::Inertia: return "mass_matrix() at this position";
  }
  return "?";
}
}  // namespace

void missing(const Data& data, Stage s, const char* function) noexcept {
  std::fprintf(stderr, "lindelta: %s needs %s first (Data holds:", function, name(s));
  const char* held[] = {"position", "jacobian", "velocity", "acceleration", "inertia"};
  bool any = false;
  for (int k = 0; k < 5; ++k)
    if (data.stages & (1u << k)) std::fprintf(stderr, " %s", held[k]), any = true;
  std::fprintf(stderr, "%s)\n", any ? "" : " nothing");
  std::abort();
}
#endif

}  // namespace lindelta::stage
