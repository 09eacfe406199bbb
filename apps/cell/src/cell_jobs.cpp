// move and pick_place: checked on the server thread, accepted on the cell
// thread (state, queue), planned on the planner thread, queued back on the
// cell thread in the order they were sent.
#include <fmt/format.h>

#include <cmath>

#include "cell_impl.hpp"
#include "lindelta/io/json_escape.hpp"
#include "lindelta/rt/periodic.hpp"

namespace lindelta::cell {

using serve::Access;
using serve::Call;
using serve::Responder;

namespace {
constexpr serve::Range kCoordinate{-10.0, 10.0};
constexpr serve::Range kPayload{0.0, 100.0};

Profile profile_of(const serve::Params& p) {
  const std::string s = p.string_or("profile", "time-optimal");
  if (s == "time-optimal") return Profile::TimeOptimal;
  if (s == "jerk-limited") return Profile::JerkLimited;
  throw serve::BadParams("profile", "must be \"time-optimal\" or \"jerk-limited\", got \"" + s + "\"");
}

Vec3 vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
}  // namespace

void Cell::Impl::add_job_methods() {
  server->add_method("move", Access::motion, [this](Call& c) {
    c.params().only({"to", "profile", "payload"});
    JobRequest job;
    job.kind = JobKind::Move;
    job.to = vec(c.params().vec3("to", kCoordinate));
    job.profile = profile_of(c.params());
    job.payload = c.params().number_or("payload", 0.0, kPayload);
    on_cell(*this, c, [this, job](Responder& r) { accept_job(job, r); });
  });
  server->add_method("pick_place", Access::motion, [this](Call& c) {
    c.params().only({"pick", "place", "lift", "payload", "profile"});
    JobRequest job;
    job.kind = JobKind::PickPlace;
    job.pick = vec(c.params().vec3("pick", kCoordinate));
    job.to = vec(c.params().vec3("place", kCoordinate));
    job.lift = c.params().number_or("lift", 0.025, {0.0, 0.5});
    if (!(job.lift > 0)) throw serve::BadParams("lift", "must be in (0, 0.5], got 0");
    job.profile = profile_of(c.params());
    job.payload = c.params().number_or("payload", 0.0, kPayload);
    on_cell(*this, c, [this, job](Responder& r) { accept_job(job, r); });
  });
}

void Cell::Impl::accept_job(JobRequest job, Responder r) {
  const char* method = job.kind == JobKind::Move ? "move" : "pick_place";
  check_motion_allowed(method);
  if (snap.jogging || monotonic_s() - last_jog < setup.config.manual.deadman)
    throw refused(method, err::busy, "jogging: a job waits for the jog to end");
  if (outstanding >= setup.config.serve.queue)
    throw refused(method, err::busy, fmt::format("{} jobs are queued (serve.queue)", outstanding));
  job.id = next_job++;
  job.epoch = epoch;
  if (outstanding == 0) job.from = snap.rest;
  ++outstanding;
  planner->post([this, job, r] { plan(job, r); });
}

// Where the job goes, planned whole; a part that cannot be planned refuses
// the job and leaves the planner's start where it was.
void Cell::Impl::plan(JobRequest job, Responder r) {
  if (job.from) planned_end = *job.from;
  double duration = 0;
  try {
    std::vector<Part> parts = plan_parts(job, planned_end, duration);
    planned_end = job.to;
    cell_thread->post([this, job, parts = std::move(parts), duration, r]() mutable { planned(job, std::move(parts), duration, r); });
  } catch (const MoveError& e) {
    refuse_plan(job, e.what(), e.point, e.move, r);
  } catch (const std::exception& e) {  // the planner's own checks (std::invalid_argument): the job is refused too
    refuse_plan(job, e.what(), Vec3::Constant(std::nan("")), 0, r);
  }
}

void Cell::Impl::refuse_plan(const JobRequest& job, const std::string& why, const Vec3& point, int move, Responder r) {
  {
    cell_thread->post([this, job, why, point, move, r] {
      --outstanding;
      const char* method = job.kind == JobKind::Move ? "move" : "pick_place";
      r.fail(err::unreachable, fmt::format("{} refused in state {}: unreachable: {}", method, to_string(state()), why),
             fmt::format(R"({{"state":"{}","point":{},"reason":"{}","move":{}}})", to_string(state()), vec_json(point),
                         io::json_escape(why), move));
    });
  }
}

std::vector<Part> Cell::Impl::plan_parts(const JobRequest& job, const Vec3& from, double& duration) const {
  MovePlanOptions o = plan_options;
  o.profile = job.profile;
  const double base = setup.robot.m_load;
  std::vector<Part> parts;
  std::vector<std::unique_ptr<MovePlan>> owned;  // until every part is planned: a later part that fails frees them
  auto add = [&](const Vec3& start, const std::vector<Move>& moves, double payload) {
    Robot carrying = robot;
    carrying.m_load = payload;
    owned.push_back(std::make_unique<MovePlan>(plan_moves(carrying, start, moves, o, payload)));
    duration += owned.back()->duration();
    Part p;
    p.motion = owned.back().get();
    p.job = job.id;
    p.epoch = job.epoch;
    p.payload = payload;
    p.target = job.to;
    p.kind = job.kind;
    parts.push_back(p);
  };
  if (job.kind == JobKind::Move) {
    add(from, {Move{job.to, 0, 0, 0}}, base + job.payload);
  } else {
    if ((from - job.pick).norm() > 1e-6) add(from, {Move{job.pick, 0, 0, 0}}, base);
    const Vec3 up(0, 0, job.lift);
    const double blend = job.lift / 2;
    add(job.pick, {Move{job.pick + up, blend, 0, 0}, Move{job.to + up, blend, 0, 0}, Move{job.to, 0, 0, 0}},
        base + job.payload);
  }
  for (std::size_t k = 0; k < parts.size(); ++k) {
    parts[k].first = k == 0;
    parts[k].last = k + 1 == parts.size();
  }
  for (auto& plan : owned) static_cast<void>(plan.release());  // the parts own them now
  return parts;
}

void Cell::Impl::planned(const JobRequest& job, std::vector<Part> parts, double duration, Responder r) {
  const char* method = job.kind == JobKind::Move ? "move" : "pick_place";
  auto drop = [&](int code, const std::string& why) {
    for (Part& p : parts) delete p.motion;
    --outstanding;
    r.fail(code, fmt::format("{} refused in state {}: {}", method, to_string(state()), why),
           fmt::format(R"({{"state":"{}"}})", to_string(state())));
  };
  if (job.epoch != epoch) return drop(err::cancelled, "a stop came while it was being planned");
  if (state() == GroupState::ErrorStop) return drop(err::faulted, "a fault came while it was being planned");
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (!target->submit(parts[k])) {
      // Cannot happen within serve.queue (the ring holds two parts per job): refuse what is left.
      for (std::size_t j = k; j < parts.size(); ++j) delete parts[j].motion;
      --outstanding;
      return static_cast<void>(r.fail(err::busy, "the cycle's queue is full", R"({"state":"moving"})"));
    }
  }
  r.reply(fmt::format(R"({{"id":{},"duration":{}}})", job.id, num(duration)));
  log_event(fmt::format(R"({{"t":{},"event":"queued","id":{},"kind":"{}","target":{},"duration":{}}})", num(monotonic_s()),
                        job.id, method, vec_json(job.to), num(duration)));
}

}  // namespace lindelta::cell
