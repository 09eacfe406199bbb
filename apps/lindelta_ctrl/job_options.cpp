#include "job_options.hpp"

#include <fmt/format.h>

#include "lindelta/config/moves_file.hpp"
#include "lindelta/config/number_text.hpp"
#include "lindelta/control/motion_check.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"

namespace lindelta_ctrl {

using namespace lindelta;

namespace {

constexpr NumberRange kLift{0, 0.5, true, false, "m"};
constexpr NumberRange kBlend{0, 0.5, false, false, "m"};
constexpr NumberRange kJerk{0, 1e7, true, false, "m/s³"};
constexpr NumberRange kCoordinate{-10, 10, false, false, "m"};
// "1e5" is 100000, a count like any other; "abc" and "1.5" are not counts, "1e6" is one too many.
constexpr NumberRange kCycles{1, 100000, false, false, "", true};

Vec3 point(const std::string& flag, const std::string& text) {
  std::vector<std::string> parts;
  std::size_t a = 0;
  for (std::size_t b; (b = text.find(',', a)) != std::string::npos; a = b + 1) parts.push_back(text.substr(a, b - a));
  parts.push_back(text.substr(a));
  if (parts.size() != 3)
    throw run::StatusError(run::ExitStatus::Usage,
                           fmt::format("{}: expected X,Y,Z in metres (got {})", flag, quote_input(text)));
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    std::string why;
    const auto v = parse_number(parts[static_cast<std::size_t>(i)], kCoordinate, why);
    if (!v) throw run::StatusError(run::ExitStatus::Usage, fmt::format("{}: {}: {}", flag, "XYZ"[i], why));
    p[i] = *v;
  }
  return p;
}

}  // namespace

void add_job_options(CLI::App* sub, JobArgs& a) {
  sub->add_option("--moves", a.moves, "the user's moves (YAML, docs/motion.md) instead of --trajectory");
  sub->add_flag("--pick-place", a.pick_place, "pick-and-place cycles (--pick, --place, --lift) instead of --trajectory");
  a.for_pick_place = {
      sub->add_option("--pick", a.pick, "pick point X,Y,Z [m]"),
      sub->add_option("--place", a.place, "place point X,Y,Z [m]"),
      add_number(sub, "--lift", a.lift, "rise and descend this far above pick and place [m]", kLift)->capture_default_str(),
      add_number(sub, "--blend", a.blend, "corner radius above pick and place [m] (default: lift / 2)", kBlend),
      sub->add_option("--cycles", a.cycles, "pick-and-place cycles (pick → place → pick) (" + kCycles.describe() + ")")
          ->transform(number_in(kCycles))  // the checked text, "100000" for "1e5", is what becomes the int
          ->capture_default_str()};
  a.for_a_job = {
      sub->add_option("--profile", a.profile, "time-optimal | jerk-limited (default: the moves file's, else time-optimal)")
          ->check(CLI::IsMember({"time-optimal", "jerk-limited"})),
      add_number(sub, "--jerk", a.jerk, "jerk limit of the platform and each slider, jerk-limited profile [m/s³] (default 2000)", kJerk)};
}

void check_job_flags(const JobArgs& a) {
  const auto usage = [](const CLI::Option* o, const char* what) {
    return run::StatusError(run::ExitStatus::Usage, fmt::format("{}: {}", o->get_name(), what));
  };
  if (a.pick_place && !a.moves.empty()) throw run::StatusError(run::ExitStatus::Usage, "--moves and --pick-place: give one job");
  if (!a.pick_place)
    for (const CLI::Option* o : a.for_pick_place)
      if (o->count()) throw usage(o, "only with --pick-place");
  if (!wants_job(a))
    for (const CLI::Option* o : a.for_a_job)
      if (o->count()) throw usage(o, "only with a job (--moves or --pick-place)");
  if (wants_job(a))
    for (const CLI::Option* o : a.not_with_a_job)
      if (o->count()) throw usage(o, "not with a job (--moves, --pick-place): give one");
}

bool wants_job(const JobArgs& a) { return a.pick_place || !a.moves.empty(); }

JobSpec make_job(const JobArgs& a, const Setup& setup) {
  const auto usage = [](const std::string& s) { return run::StatusError(run::ExitStatus::Usage, s); };
  check_job_flags(a);
  JobSpec job;
  const ControllerConfig& cfg = setup.config;
  if (a.pick_place) {
    if (a.pick.empty() || a.place.empty()) throw usage("--pick-place needs --pick X,Y,Z and --place X,Y,Z");
    PickPlace pp;
    pp.pick = point("--pick", a.pick);
    pp.place = point("--place", a.place);
    pp.lift = a.lift;
    pp.blend = a.blend.value_or(-1);
    pp.cycles = a.cycles;
    job.pick_place = pp;
    job.start = pp.pick;
    job.cycles = a.cycles;
    job.name = fmt::format("pick-place × {}", a.cycles);
    job.options.limits = motion_limits(cfg);
    job.options.check_rate = cfg.cycle_rate;
  } else {
    const MovesFile f = load_moves(a.moves, cfg);
    job.moves = f.moves;
    job.start = f.start;
    job.payload = f.payload;
    job.options = plan_options(f, cfg);
    job.name = "moves " + a.moves;
  }
  if (a.profile == "time-optimal") job.options.profile = Profile::TimeOptimal;
  if (a.profile == "jerk-limited") job.options.profile = Profile::JerkLimited;
  if (a.jerk) job.options.jerk = *a.jerk;
  return job;
}

std::shared_ptr<const Trajectory> plan_job(const JobSpec& job, const Robot& robot, const Vec3& from) {
  if (job.pick_place) return std::make_shared<const RepeatedCycle>(plan_pick_place(robot, from, *job.pick_place, job.options));
  std::vector<Move> moves;
  if (job.start && (*job.start - from).norm() > 1e-9) moves.push_back({*job.start, 0, 0, 0});
  moves.insert(moves.end(), job.moves.begin(), job.moves.end());
  return std::make_shared<const MovePlan>(plan_moves(robot, from, moves, job.options));
}

}  // namespace lindelta_ctrl
