// A geometric path travelled with a speed profile: the Trajectory a move (or a
// rest-to-rest run of blended moves) becomes. With s(t) from the profile and
// P(s) from the path: Ṗ = P' ṡ, P̈ = P' s̈ + P'' ṡ² (exact, no differencing).
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "lindelta/trajectory/path.hpp"
#include "lindelta/trajectory/speed_profile.hpp"
#include "lindelta/trajectory/trajectory.hpp"

namespace lindelta {

class TimeScaledPath final : public Trajectory {
 public:
  TimeScaledPath(std::shared_ptr<const BlendedPath> path, SpeedProfile profile,
                 std::optional<double> payload = std::nullopt, std::string name = "move");

  double duration() const noexcept override { return profile_.duration(); }
  TrajectoryPoint sample(double t) const noexcept override;
  std::optional<double> payload() const noexcept override { return payload_; }
  std::string_view name() const noexcept override { return name_; }

  const BlendedPath& path() const noexcept { return *path_; }
  const SpeedProfile& profile() const noexcept { return profile_; }

 private:
  std::shared_ptr<const BlendedPath> path_;
  SpeedProfile profile_;
  std::optional<double> payload_;
  std::string name_;
};

}  // namespace lindelta
