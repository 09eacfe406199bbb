#include "lindelta/calibrate/validate.hpp"

#include <cmath>

#include "lindelta/calibrate/error.hpp"

namespace lindelta::calibrate {
namespace {

struct Sum {
  double sq = 0;
  Residuals r;
  void add(double e, int k) {
    sq += e * e;
    if (e > r.max) r.max = e, r.worst = k;
  }
  Residuals done(std::size_t n) {
    r.rms = n ? std::sqrt(sq / static_cast<double>(n)) : 0;
    return r;
  }
};

}  // namespace

PositionCheck check_positions(const Robot& robot, const Calibration& cal, const MeasurementFile& held) {
  PositionCheck pc;
  pc.poses = held.rows.size();
  pc.has_exact = held.has_exact;
  Sum b, a, eb, ea;
  for (std::size_t k = 0; k < held.rows.size(); ++k) {
    const Measurement& m = held.rows[k];
    Vec3 P0, P1;
    if (!platform(robot, cal.nominal, m.rho, P0) || !platform(robot, cal.geometry, m.rho, P1))
      throw CalibrateError(held.path + ":" + std::to_string(m.line) + ": the slider positions have no platform pose for robot '" +
                           robot.name + "': a file from another robot, or the wrong --config");
    // In the device's frame, where the measurement was made.
    const Vec3 before = cal.frame_nominal.inverse(P0), after = cal.frame.inverse(P1);
    const int row = static_cast<int>(k);
    b.add((before - m.m).norm(), row);
    a.add((after - m.m).norm(), row);
    if (m.exact) {
      eb.add((before - *m.exact).norm(), row);
      ea.add((after - *m.exact).norm(), row);
    }
  }
  pc.before = b.done(pc.poses);
  pc.after = a.done(pc.poses);
  pc.exact_before = eb.done(pc.poses);
  pc.exact_after = ea.done(pc.poses);
  return pc;
}

}  // namespace lindelta::calibrate
