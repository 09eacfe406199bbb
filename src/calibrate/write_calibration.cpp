#include "lindelta/calibrate/write_calibration.hpp"

#include <fmt/format.h>
#include <tinyxml.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lindelta/calibrate/error.hpp"
#include "lindelta/identify/write_setup.hpp"
#include "lindelta/io/line_writer.hpp"
#include "lindelta/io/write_error.hpp"
#include "lindelta/sim/tracker.hpp"

namespace lindelta::calibrate {
namespace {

namespace fs = std::filesystem;

std::string g15(double v) { return fmt::format("{:.15g}", v); }
std::string xyz_text(const Vec3& v) { return g15(v.x()) + " " + g15(v.y()) + " " + g15(v.z()); }

TiXmlElement* named(TiXmlElement* root, const char* tag, const std::string& name) {
  for (TiXmlElement* e = root->FirstChildElement(tag); e; e = e->NextSiblingElement(tag))
    if (const char* n = e->Attribute("name"); n && name == n) return e;
  return nullptr;
}

// The joint whose <child link> is `child`.
TiXmlElement* joint_to(TiXmlElement* root, const std::string& child) {
  for (TiXmlElement* e = root->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    if (const TiXmlElement* c = e->FirstChildElement("child"); c && c->Attribute("link") && child == c->Attribute("link")) return e;
  return nullptr;
}

// The first revolute joint hanging from `parent` (the slider's U joint).
TiXmlElement* joint_from(TiXmlElement* root, const std::string& parent) {
  for (TiXmlElement* e = root->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const TiXmlElement* p = e->FirstChildElement("parent");
    const char* type = e->Attribute("type");
    if (p && p->Attribute("link") && parent == p->Attribute("link") && type &&
        (std::string(type) == "revolute" || std::string(type) == "continuous"))
      return e;
  }
  return nullptr;
}

TiXmlElement* child(TiXmlElement* e, const char* tag) {
  TiXmlElement* c = e->FirstChildElement(tag);
  if (!c) c = e->InsertEndChild(TiXmlElement(tag))->ToElement();
  return c;
}

Vec3 triple(const TiXmlElement* e, const char* attr) {
  Vec3 v = Vec3::Zero();
  if (const char* s = e ? e->Attribute(attr) : nullptr) {
    std::istringstream in(s);
    in >> v.x() >> v.y() >> v.z();
  }
  return v;
}

struct Failure {
  std::string file;
  [[noreturn]] void operator()(const std::string& what) const { throw CalibrateError(file + ": " + what); }
};

// rail_i's origin and axis give f0_i and s_i; its <limit> the travel; link_i_tip's origin l_i.
void write_chain(TiXmlElement* root, int i, const Chain& old, const Geometry& g, double shift, const Failure& fail) {
  const std::string n = std::to_string(i + 1);
  const auto k = static_cast<std::size_t>(i);
  TiXmlElement* rail = named(root, "joint", "rail_" + n);
  const TiXmlElement* rc = rail ? rail->FirstChildElement("child") : nullptr;
  if (!rc || !rc->Attribute("link")) fail("joint rail_" + n + " names no child link");
  const std::string slider = rc->Attribute("link");
  TiXmlElement* u = joint_from(root, slider);
  if (!u) fail("no universal joint hangs from " + slider);
  TiXmlElement* origin = child(rail, "origin");
  const Mat3 R = sim::rpy_matrix(triple(origin, "rpy"));
  const Vec3 f1 = triple(u->FirstChildElement("origin"), "xyz");
  origin->SetAttribute("xyz", xyz_text(g.f0[k] - R * f1));
  child(rail, "axis")->SetAttribute("xyz", xyz_text(R.transpose() * g.s[k].normalized()));
  TiXmlElement* limit = child(rail, "limit");
  limit->SetAttribute("lower", g15(old.d_min + shift));
  limit->SetAttribute("upper", g15(old.d_max + shift));

  TiXmlElement* tip = joint_to(root, "link_" + n + "_tip");
  if (!tip) fail("no joint carries link_" + n + "_tip");
  TiXmlElement* to = child(tip, "origin");
  const Vec3 p = triple(to, "xyz");
  const Vec3 p_new = p * (g.l[i] / p.norm());
  to->SetAttribute("xyz", xyz_text(p_new));
  TiXmlElement* link = named(root, "link", "link_" + n);
  TiXmlElement* inertial = link ? link->FirstChildElement("inertial") : nullptr;
  if (!inertial) fail("link_" + n + " has no <inertial>");
  child(inertial, "origin")->SetAttribute("xyz", xyz_text(0.5 * p_new));  // the centre of mass stays at mid-length
}

// platform_joint_i's origin (in the platform's frame) gives b_i.
void write_platform_joint(TiXmlElement* root, int i, const Vec3& b, const Failure& fail) {
  const std::string n = std::to_string(i + 1);
  TiXmlElement* fl = joint_to(root, "platform");
  TiXmlElement* pj = joint_to(root, "platform_joint_" + n);
  if (!fl || !pj) fail("no joint carries platform or platform_joint_" + n);
  const Mat3 R = sim::rpy_matrix(triple(fl->FirstChildElement("origin"), "rpy"));
  child(pj, "origin")->SetAttribute("xyz", xyz_text(R.transpose() * b));
}

void write_urdf(const std::string& path, const Setup& model, const Geometry& nominal, const Geometry& g) {
  const Failure fail{path};
  TiXmlDocument doc;
  if (!doc.LoadFile(path.c_str())) fail(std::string("cannot read the URDF (") + doc.ErrorDesc() + ")");
  for (int i = 0; i < 3; ++i) {
    write_chain(doc.RootElement(), i, model.robot.chain[static_cast<std::size_t>(i)], g, g.home[i] - nominal.home[i], fail);
    if ((g.b[static_cast<std::size_t>(i)] - nominal.b[static_cast<std::size_t>(i)]).norm() > 0)
      write_platform_joint(doc.RootElement(), i, g.b[static_cast<std::size_t>(i)], fail);
  }
  if (!doc.SaveFile(path.c_str())) fail("cannot write the URDF");
}

void write_yaml(const std::string& path, const Geometry& g, const std::string& header) {
  YAML::Node y = YAML::LoadFile(path);
  for (std::size_t i = 0; i < 3; ++i) y["axes"][i]["home_offset"] = g15(g.home[static_cast<int>(i)]);
  if (y["limits"] && y["limits"]["position"]) y["limits"].remove("position");
  YAML::Emitter e;
  e << y;
  std::ofstream out(path);
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  out << e.c_str() << "\n";
  if (!out) throw CalibrateError(path + ": cannot write");
}

void read_back(const std::string& yaml, const Geometry& g, const Setup& model, const Geometry& nominal) {
  const Setup back = load_setup(yaml);
  const Geometry b = geometry_of(back);
  const auto bad = [&](const std::string& what, double got, double want) {
    if (std::abs(got - want) > 1e-12)
      throw CalibrateError(fmt::format("{}: reads back {} = {:.15g} instead of {:.15g}", yaml, what, got, want));
  };
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    for (int a = 0; a < 3; ++a) {
      bad(fmt::format("f0_{}[{}]", i + 1, a), b.f0[k][a], g.f0[k][a]);
      bad(fmt::format("s_{}[{}]", i + 1, a), b.s[k][a], g.s[k].normalized()[a]);
      bad(fmt::format("b_{}[{}]", i + 1, a), b.b[k][a], g.b[k][a]);
    }
    bad(fmt::format("l_{}", i + 1), b.l[i], g.l[i]);
    bad(fmt::format("axes[{}].home_offset", i), b.home[i], g.home[i]);
    const double shift = g.home[i] - nominal.home[i];
    bad(fmt::format("rail_{} lower travel", i + 1), back.robot.chain[k].d_min, model.robot.chain[k].d_min + shift);
    bad(fmt::format("rail_{} upper travel", i + 1), back.robot.chain[k].d_max, model.robot.chain[k].d_max + shift);
  }
}

}  // namespace

namespace {

std::vector<std::string> changes(const Setup& model, const Geometry& a, const Geometry& b, bool had_position) {
  std::vector<std::string> out;
  constexpr double deg = 180.0 / M_PI;
  const auto v = [](const Vec3& p) { return fmt::format("({:.6f}, {:.6f}, {:.6f})", p.x(), p.y(), p.z()); };
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int n = i + 1;
    if ((b.f0[k] - a.f0[k]).norm() > 1e-12)
      out.push_back(fmt::format("rail_{} <origin> (f0_{}): {} → {} m, moved {:.3f} mm ({:.3f} mm along the rail)", n, n,
                                v(a.f0[k]), v(b.f0[k]), (b.f0[k] - a.f0[k]).norm() * 1e3, (b.f0[k] - a.f0[k]).dot(b.s[k]) * 1e3));
    if ((b.b[k] - a.b[k]).norm() > 1e-12)
      out.push_back(fmt::format("platform_joint_{} (b_{}): {} → {} m, moved {:.3f} mm", n, n, v(a.b[k]), v(b.b[k]),
                                (b.b[k] - a.b[k]).norm() * 1e3));
    if ((b.s[k] - a.s[k]).norm() > 1e-12)
      out.push_back(fmt::format("rail_{} <axis> (s_{}): inclination {:.4f}° → {:.4f}°, azimuth {:.4f}° → {:.4f}° ({:.4f}° turned)",
                                n, n, inclination(a.s[k]) * deg, inclination(b.s[k]) * deg, azimuth(a.s[k]) * deg,
                                azimuth(b.s[k]) * deg, std::acos(std::clamp(a.s[k].dot(b.s[k]), -1.0, 1.0)) * deg));
    if (std::abs(b.l[i] - a.l[i]) > 1e-12)
      out.push_back(fmt::format("link_{}_tip (l_{}): {:.4f} → {:.4f} mm ({:+.4f} mm)", n, n, a.l[i] * 1e3, b.l[i] * 1e3,
                                (b.l[i] - a.l[i]) * 1e3));
    const double shift = b.home[i] - a.home[i];
    if (std::abs(shift) > 1e-12) {
      out.push_back(fmt::format("axes[{}].home_offset: {:.7g} → {:.7g} m ({:+.4f} mm)", i, a.home[i], b.home[i], shift * 1e3));
      const Chain& ch = model.robot.chain[k];
      out.push_back(fmt::format("rail_{} <limit> (travel): [{:.7g}, {:.7g}] → [{:.7g}, {:.7g}] m (the same physical ends, "
                                "counted from the new home offset)", n, ch.d_min, ch.d_max, ch.d_min + shift, ch.d_max + shift));
    }
  }
  if (had_position) out.emplace_back("limits.position: removed (each rail's travel is in its URDF <limit> now)");
  return out;
}

}  // namespace

WrittenCalibration write_calibration(const std::string& model_yaml, const Geometry& g, const std::string& out_yaml,
                                     const std::string& header) {
  const Setup model = load_setup(model_yaml);
  const Geometry nominal = geometry_of(model);
  const YAML::Node old = YAML::LoadFile(model_yaml);
  const bool had_position = old["limits"] && old["limits"]["position"];
  WrittenCalibration w;
  w.yaml = out_yaml;
  w.urdf = fs::path(out_yaml).replace_extension(".urdf").string();
  // A folder or file that cannot be written fails here, with the system's reason.
  if (const fs::path dir = fs::path(out_yaml).parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw io::WriteError(dir.string(), ec.value());
  }
  io::write_file(out_yaml, "");
  try {
    // A copy of the model's setup (masses unchanged), then its geometry replaced.
    identify::write_setup(model_yaml, model.robot, out_yaml, header);
    write_urdf(w.urdf, model, nominal, g);
    write_yaml(out_yaml, g, header);
    read_back(out_yaml, g, model, nominal);
  } catch (...) {
    std::error_code ec;
    fs::remove(w.yaml, ec);
    fs::remove(w.urdf, ec);
    throw;
  }
  w.changes = changes(model, nominal, g, had_position);
  return w;
}

}  // namespace lindelta::calibrate
