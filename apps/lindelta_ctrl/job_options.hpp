// The user's own job on the command line, shared by plan and run:
//   --moves FILE.yaml
//   --pick-place --pick X,Y,Z --place X,Y,Z [--lift H] [--blend R] [--cycles N]
//   [--profile time-optimal|jerk-limited] [--jerk J]
// Parsing and wiring only; the moves file reader and the planner are in the library.
#pragma once
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/trajectory/moves.hpp"
#include "lindelta/trajectory/repeated_cycle.hpp"

namespace lindelta_ctrl {

struct JobArgs {
  std::string moves, pick, place, profile;
  bool pick_place = false;
  double lift = 0.025;
  std::optional<double> blend, jerk;
  int cycles = 1;
  // Flags that mean something only with --pick-place, only with a job, or only without one
  // (check_job_flags): given where they do not apply they are an error, never ignored.
  std::vector<const CLI::Option*> for_pick_place, for_a_job, not_with_a_job;
};

// Adds the options to `sub`; `payload` is the subcommand's own --payload.
void add_job_options(CLI::App* sub, JobArgs& a);

// The job as planned: its moves from `start` (plan: the file's start, else
// its first target, or the pick point; run: where the robot stands, moving
// first to the file's start or the pick point if there is one), the options
// and payload to plan them with. Throws StatusError (usage) or ConfigError.
struct JobSpec {
  std::string name;                // "moves FILE", "pick-place × N"
  std::vector<lindelta::Move> moves;  // a moves file's
  std::optional<lindelta::PickPlace> pick_place;  // or pick-and-place cycles: one planned, repeated
  std::optional<lindelta::Vec3> start;  // where the job begins
  lindelta::MovePlanOptions options;
  std::optional<double> payload;   // the file's
  int cycles = 0;                  // pick-and-place cycles (0: a moves file)
};
bool wants_job(const JobArgs& a);
// Throws StatusError (usage) naming a flag given where it does not apply.
void check_job_flags(const JobArgs& a);
JobSpec make_job(const JobArgs& a, const lindelta::Setup& setup);
// The job planned from rest at `from` with the robot as given (its payload):
// a MovePlan of the moves (to the job's start first if it is elsewhere), or a
// RepeatedCycle of the pick-and-place cycles. Throws MoveError.
std::shared_ptr<const lindelta::Trajectory> plan_job(const JobSpec& job, const lindelta::Robot& robot,
                                                     const lindelta::Vec3& from);

}  // namespace lindelta_ctrl
