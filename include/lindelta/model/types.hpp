// Fixed-size types and the status every per-cycle function returns.
#pragma once
#include <Eigen/Dense>
#include <cstdint>
#include <string_view>

namespace lindelta {

// A linear delta: three chains, three rails, three drives.
inline constexpr int kAxes = 3;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Per-cycle functions never throw; they return one of these and leave the
// offending chain (0..2, or -1) in Data::chain.
enum class Status : std::uint8_t {
  Ok = 0,
  NonFinite,     // an input was NaN or infinite
  Unreachable,   // IK: a link cannot reach its platform joint (Δ_i < 0)
  OutOfTravel,   // a slider position outside [d_min, d_max]
  Singular,      // a singularity margin below the robot's threshold
  Inconsistent,  // FK: the three slider positions admit no platform pose
};

constexpr std::string_view to_string(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::NonFinite: return "non-finite input";
    case Status::Unreachable: return "unreachable (link too short)";
    case Status::OutOfTravel: return "outside rail travel";
    case Status::Singular: return "singular configuration";
    case Status::Inconsistent: return "inconsistent slider positions";
  }
  return "unknown";
}

}  // namespace lindelta
