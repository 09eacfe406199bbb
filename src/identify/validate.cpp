#include "lindelta/identify/validate.hpp"

#include <fmt/format.h>

#include <iterator>
#include <optional>

#include "lindelta/identify/error.hpp"
#include "lindelta/identify/filter.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/model/regressor.hpp"

namespace lindelta::identify {

Validation validate(const Robot& before_in, const Robot& after_in, const RunLog& log, const FilterOptions& filter,
                    const std::string& csv) {
  Robot before = before_in, after = after_in;
  if (log.trajectory_payload) before.m_load = after.m_load = *log.trajectory_payload;
  Validation v;
  v.payload = after.m_load;
  const DynParams tb = dyn_params(before), ta = dyn_params(after);
  // The log first (a run that never moved is refused before any file exists),
  // then the record through a LineWriter: a full disk is a WriteError naming
  // the file, never an abort in an ostream's destructor.
  const std::vector<Stretch> stretches = motion_states(log, filter);
  std::optional<io::LineWriter> out;
  std::string row;
  if (!csv.empty()) {
    out.emplace(csv);
    out->append("t,tau_meas1,tau_meas2,tau_meas3,tau_before1,tau_before2,tau_before3,tau_after1,tau_after2,tau_after3\n");
  }
  Data data;
  Regressor Y;
  Vec3 sb = Vec3::Zero(), sa = Vec3::Zero(), sm = Vec3::Zero(), sbf = Vec3::Zero(), saf = Vec3::Zero();
  const IirFilter lowpass = butterworth_lowpass(filter.order, filter.cutoff_hz, 1.0 / log.period);
  for (const Stretch& st : stretches) {
    std::array<std::vector<double>, 6> res;  // measured − predicted, before (0..2) and after (3..5)
    for (const Observation& o : st) {
      const Status s = joint_regressor(before, data, o.d, o.d_dot, o.d_ddot, Y);
      if (s == Status::NonFinite || s == Status::Inconsistent)
        throw IdentifyError(fmt::format("{}: t = {:.3f} s: measured slider positions: {}", log.path, o.t, to_string(s)));
      // Same geometry: one regressor serves both parameter sets.
      const Vec3 pb = Y * tb, pa = Y * ta;
      sb += (o.tau - pb).cwiseAbs2();
      sa += (o.tau - pa).cwiseAbs2();
      sm += o.tau.cwiseAbs2();
      for (int i = 0; i < 3; ++i) {
        res[static_cast<std::size_t>(i)].push_back(o.tau[i] - pb[i]);
        res[static_cast<std::size_t>(i) + 3].push_back(o.tau[i] - pa[i]);
      }
      ++v.samples;
      if (out) {
        row.clear();
        fmt::format_to(std::back_inserter(row), "{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
                       o.t, o.tau[0], o.tau[1], o.tau[2], pb[0], pb[1], pb[2], pa[0], pa[1], pa[2]);
        out->append(row);
      }
    }
    for (std::size_t c = 0; c < 6; ++c)
      for (double e : filtfilt(lowpass, res[c])) (c < 3 ? sbf : saf)[static_cast<int>(c % 3)] += e * e;
  }
  if (out && !out->close()) out->throw_error();
  const double n = static_cast<double>(v.samples);
  v.rms_before = (sb / n).cwiseSqrt();
  v.rms_after = (sa / n).cwiseSqrt();
  v.rms_measured = (sm / n).cwiseSqrt();
  v.rms_before_filtered = (sbf / n).cwiseSqrt();
  v.rms_after_filtered = (saf / n).cwiseSqrt();
  return v;
}

}  // namespace lindelta::identify
