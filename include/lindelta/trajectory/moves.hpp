// The user's own work: a list of moves — straight lines between Cartesian
// points of the platform, corners blended within a radius, dwells — planned
// into one Trajectory, time-optimal under the motors' torque limits or
// jerk-limited (docs/motion.md). A move ends at rest where it has no blend,
// has a dwell, or is the last, and where the path turns back (no blend can
// pass a reversal); a run of moves between two rests is one blended path,
// scaled as a whole. Every sample the plan will be followed at is checked
// with the shared per-sample check (limit_check.hpp), the jerk too for a
// jerk-limited plan. Many identical cycles: repeated_cycle.hpp. Planning is
// the set-up path (allocates, throws MoveError); sampling the plan is
// noexcept and allocation-free.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/jerk_limited.hpp"
#include "lindelta/trajectory/limit_check.hpp"
#include "lindelta/trajectory/time_optimal.hpp"
#include "lindelta/trajectory/time_scaled_path.hpp"
#include "lindelta/error.hpp"

namespace lindelta {

enum class Profile : std::uint8_t { TimeOptimal, JerkLimited };
const char* to_string(Profile p) noexcept;  // "time-optimal", "jerk-limited"

struct Move {
  Vec3 to = Vec3::Zero();  // [m] platform centre P, base frame
  double blend = 0;        // [m] leave the line this far before `to` into the next move (0: stop at `to`)
  double dwell = 0;        // [s] wait at `to` (a stop)
  int line = 0;            // where a moves file gave it (for messages), 0 if not from a file
};

struct MovePlanOptions {
  Profile profile = Profile::TimeOptimal;
  MotionLimits limits;    // torque per motor, slider speed and acceleration
  double jerk = 2000;      // [m/s³] along the path, jerk-limited profile
  // Plan this fraction inside every limit: the grid keeps the limits at its
  // points, between them the exact model may differ by ~0.1 %; every sample
  // is then checked (at `check_rate`) with the exact model.
  double margin = 0.005;
  double check_rate = 1000;  // [Hz]
};

// A move that cannot be planned: names it (1-based), where it comes from and
// the point, e.g. "move 3 (line 12, to [0.3, 0, -0.9]): at (0.28, 0, -0.9) m: unreachable".
class MoveError : public Error {
 public:
  MoveError(int move, const Vec3& point, const std::string& what, LimitKind kind = LimitKind::Model)
      : Error(ErrorKind::Motion, what), move(move), point(point), kind(kind) {}
  int move;   // 1-based, 0 for the list as a whole
  Vec3 point;
  LimitKind kind;  // Model: the moves themselves (out of reach, bad input); else the limit no scaling keeps
};

// When move k is under way: it starts at `begin`, is at its target (at rest,
// or in its corner) at `arrive`, and hands over to the next at `end` (after
// its dwell).
struct MoveSpan {
  double begin = 0, arrive = 0, end = 0;
};

class MovePlan final : public Trajectory {
 public:
  double duration() const noexcept override { return duration_; }
  TrajectoryPoint sample(double t) const noexcept override;
  std::optional<double> payload() const noexcept override { return payload_; }
  std::string_view name() const noexcept override { return "moves"; }
  std::string part(double t) const override;  // "move 3 (line 12, to [0.3, 0, -0.9])"
  int parts() const noexcept override { return static_cast<int>(moves_.size()); }
  int part_at(double t) const noexcept override { return move_at(t); }
  std::string part_name(int index) const override;

  const std::vector<Move>& moves() const noexcept { return moves_; }
  const std::vector<MoveSpan>& spans() const noexcept { return spans_; }
  int move_at(double t) const noexcept;  // 0-based index of the move under way at t
  Profile profile() const noexcept { return profile_; }
  // The rest-to-rest runs of blended moves, with their start times.
  struct Segment {
    double t0 = 0;
    std::shared_ptr<const TimeScaledPath> motion;
    int first = 0, last = 0;  // moves (0-based, inclusive)
    std::vector<PathLimits> jerk_limits;  // jerk-limited profile: per piece of its path
  };
  const std::vector<Segment>& segments() const noexcept { return segments_; }
  const Vec3& start() const noexcept { return start_; }

 private:
  friend class MovePlanner;  // plan_moves' builder (moves.cpp)
  std::vector<Move> moves_;
  std::vector<MoveSpan> spans_;
  std::vector<Segment> segments_;
  Vec3 start_ = Vec3::Zero();
  double duration_ = 0;
  std::optional<double> payload_;
  Profile profile_ = Profile::TimeOptimal;
};

// Plans `moves` from rest at `start` with the robot carrying `payload` (kg;
// nullopt: robot.m_load). Throws MoveError naming the move and the point for
// an unreachable point (the start and the points it stops at are checked
// first), a path leaving the workspace or crossing a singularity margin, a
// path no scaling can keep within the limits, or a sample of the plan that
// exceeds one.
MovePlan plan_moves(const Robot& robot, const Vec3& start, const std::vector<Move>& moves,
                    const MovePlanOptions& options, std::optional<double> payload = std::nullopt);

// The pick-and-place macro: from the pick point rise `lift` (along +z), travel
// to `lift` above the place point, descend; back the same way. One cycle is
// pick → place → pick, at rest (for `dwell`) at both points; the corners are
// blended by `blend` (< 0: lift / 2, which keeps the last half of each
// descent vertical).
struct PickPlace {
  Vec3 pick = Vec3::Zero(), place = Vec3::Zero();
  double lift = 0.025;  // [m]
  double blend = -1;    // [m]
  double dwell = 0;     // [s]
  int cycles = 1;
};
// The moves of `cycles` cycles, starting at the pick point (6 per cycle: for
// many cycles plan_pick_place plans one and repeats it). Throws std::invalid_argument.
std::vector<Move> pick_place_moves(const PickPlace& pp);

// "move 3 (line 12, to [0.3, 0, -0.9])".
std::string describe(const std::vector<Move>& moves, int index);

}  // namespace lindelta
