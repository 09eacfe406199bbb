#include "lindelta/identify/write_setup.hpp"

#include <fmt/format.h>
#include <tinyxml.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lindelta/config/load.hpp"
#include "lindelta/identify/error.hpp"
#include "lindelta/model/regressor.hpp"

namespace lindelta::identify {
namespace {

namespace fs = std::filesystem;

std::string g(double v) { return fmt::format("{:.10g}", v); }

TiXmlElement* child_named(TiXmlElement* root, const char* tag, const std::string& name) {
  for (TiXmlElement* e = root->FirstChildElement(tag); e; e = e->NextSiblingElement(tag))
    if (const char* n = e->Attribute("name"); n && name == n) return e;
  return nullptr;
}

// Sets a link's mass and scales its inertia tensor by the same factor.
void set_mass(TiXmlElement* robot, const std::string& link, double mass, const std::string& urdf) {
  TiXmlElement* l = child_named(robot, "link", link);
  TiXmlElement* in = l ? l->FirstChildElement("inertial") : nullptr;
  TiXmlElement* m = in ? in->FirstChildElement("mass") : nullptr;
  double old = 0;
  if (!m || m->QueryDoubleAttribute("value", &old) != TIXML_SUCCESS || !(old > 0))
    throw IdentifyError(fmt::format("{}: link '{}' has no <inertial><mass> to write", urdf, link));
  m->SetAttribute("value", g(mass));
  if (TiXmlElement* I = in->FirstChildElement("inertia"))
    for (const char* k : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
      double v = 0;
      if (I->QueryDoubleAttribute(k, &v) == TIXML_SUCCESS) I->SetAttribute(k, g(v * mass / old));
    }
}

std::string rebased(const std::string& rel, const fs::path& from_dir, const fs::path& to_dir) {
  fs::path p(rel);
  if (p.is_relative()) p = from_dir / p;
  p = fs::absolute(p).lexically_normal();
  const fs::path r = p.lexically_relative(fs::absolute(to_dir).lexically_normal());
  return r.empty() ? p.string() : r.string();
}


// The model's URDF with the robot's masses, as text.
std::string identified_urdf(const std::string& urdf_path, const Robot& robot) {
  TiXmlDocument doc;
  if (!doc.LoadFile(urdf_path.c_str()))
    throw IdentifyError(fmt::format("{}: cannot read the URDF ({})", urdf_path, doc.ErrorDesc()));
  TiXmlElement* root = doc.RootElement();
  set_mass(root, "platform", robot.m_p, urdf_path);
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    TiXmlElement* rail = child_named(root, "joint", "rail_" + n);
    TiXmlElement* child = rail ? rail->FirstChildElement("child") : nullptr;
    const char* slider = child ? child->Attribute("link") : nullptr;
    if (!slider) throw IdentifyError(fmt::format("{}: joint rail_{} names no child link", urdf_path, n));
    set_mass(root, slider, robot.chain[i].m_s, urdf_path);
    set_mass(root, "link_" + n, robot.chain[i].m_l, urdf_path);
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

// The model's YAML with the robot's payload, rotor inertias and friction, naming `urdf_name`.
std::string identified_yaml(const std::string& model_yaml, const Robot& robot, const std::string& urdf_name,
                            const fs::path& model_dir, const fs::path& out_dir, const std::string& header) {
  YAML::Node y = YAML::LoadFile(model_yaml);
  y["robot"]["urdf"] = urdf_name;
  y["robot"]["payload"] = g(robot.m_load);
  for (std::size_t i = 0; i < 3; ++i) {
    YAML::Node ax = y["axes"][i];
    YAML::Node in = ax["inertia"];
    const double parts[3] = {in["rotor"].as<double>(), in["coupling"].as<double>(), in["pulley"].as<double>()};
    const double k = robot.drive[i].J_m / (parts[0] + parts[1] + parts[2]);
    in["rotor"] = g(parts[0] * k);
    in["coupling"] = g(parts[1] * k);
    in["pulley"] = g(parts[2] * k);
    ax["friction"]["coulomb"] = g(robot.drive[i].F_c);
    ax["friction"]["viscous"] = g(robot.drive[i].F_v);
    ax["friction"]["smoothing"] = g(robot.drive[i].w_c);
  }
  if (y["sim"] && y["sim"]["plant"])
    y["sim"]["plant"] = rebased(y["sim"]["plant"].as<std::string>(), model_dir, out_dir);
  YAML::Emitter e;
  e << y;
  std::string text;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + e.c_str() + "\n";
}

}  // namespace

WrittenSetup write_setup(const std::string& model_yaml, const Robot& robot, const std::string& out_yaml,
                         const std::string& header) {
  io::StagedFiles files;
  WrittenSetup w = stage_setup(model_yaml, robot, out_yaml, files, header);
  files.commit();
  return w;
}

WrittenSetup stage_setup(const std::string& model_yaml, const Robot& robot, const std::string& out_yaml,
                         io::StagedFiles& files, const std::string& header) {
  const Setup model = load_setup(model_yaml);
  WrittenSetup w;
  w.yaml = out_yaml;
  w.urdf = fs::path(out_yaml).replace_extension(".urdf").string();
  const fs::path model_dir = fs::path(model_yaml).parent_path(), out_dir = fs::path(out_yaml).parent_path();
  if (!out_dir.empty()) files.make_folder(out_dir.string());
  files.write(w.urdf, identified_urdf(model.config.urdf_path, robot));
  const std::string urdf_name = fs::path(w.urdf).filename().string();
  files.write(w.yaml, identified_yaml(model_yaml, robot, urdf_name, model_dir, out_dir, header));

  // Read back (from the staged files): the written setup must be the robot asked for.
  const Setup back = parse_setup(identified_yaml(model_yaml, robot, urdf_name + ".tmp", model_dir, out_dir, header), out_yaml);
  w.robot = back.robot;
  DynParams want = dyn_params(robot), got = dyn_params(back.robot), was = dyn_params(model.robot);
  for (int j = 0; j < kNumDynParams; ++j)
    if (std::abs(got[j] - want[j]) > 1e-8 * std::max(std::abs(want[j]), 1e-9))
      throw IdentifyError(fmt::format("{}: reads back {} = {} instead of {}", out_yaml, dyn_param_name(j), got[j], want[j]));
  if (back.robot.m_load != model.robot.m_load)
    w.changes.push_back(fmt::format("payload (robot.payload): {} → {} kg", g(model.robot.m_load), g(back.robot.m_load)));
  const DynParams before = [&] { DynParams t = was; t[0] = model.robot.m_p; return t; }();
  const DynParams after = [&] { DynParams t = got; t[0] = back.robot.m_p; return t; }();
  for (int j = 0; j < kNumDynParams; ++j) {
    if (std::abs(after[j] - before[j]) <= 1e-12 * std::max(std::abs(before[j]), 1e-12)) continue;
    const int i = (j - 1) % 3;
    const std::string where = j == 0 ? "platform mass, URDF"
                              : j < DynParamIndex::link ? fmt::format("slider_{} mass, URDF", i + 1)
                              : j < DynParamIndex::rotor ? fmt::format("link_{} mass, URDF", i + 1)
                              : j < DynParamIndex::coulomb ? fmt::format("axes[{}].inertia", i)
                              : j < DynParamIndex::viscous ? fmt::format("axes[{}].friction.coulomb", i)
                                                            : fmt::format("axes[{}].friction.viscous", i);
    const std::string rel = before[j] != 0 ? fmt::format(" ({:+.1f} %)", 100 * (after[j] - before[j]) / before[j]) : "";
    w.changes.push_back(fmt::format("{} ({}): {} → {} {}{}", j == 0 ? "m_p" : std::string(dyn_param_name(j)), where,
                                    g(before[j]), g(after[j]), dyn_param_unit(j), rel));
  }
  return w;
}

}  // namespace lindelta::identify
