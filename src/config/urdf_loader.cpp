// URDF → Robot (chains, m_p). The naming contract is documented in
// config/lindelta.urdf; every deviation from it is a ConfigError naming the
// element, never a silently different robot.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "lindelta/model/kinematics.hpp"
#include "read_text.hpp"
#include "urdf_lint.hpp"
#include "urdf_model.hpp"

namespace lindelta {
namespace {

using config_detail::num;

constexpr std::size_t kMaxUrdfBytes = 16u << 20;

std::string vec_str(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::string vec_g4(const Vec3& v) {  // 4 significant digits: computed values, not the user's
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.4g %.4g %.4g", v.x(), v.y(), v.z());
  return buf;
}

// urdfdom reports through console_bridge; collect its errors for one parse
// instead of letting them reach stderr (one clear message, ours).
class Collector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::string one_line = text;  // the ConfigError is one line
    std::replace(one_line.begin(), one_line.end(), '\n', ' ');
    messages.push_back(one_line);
  }
  std::vector<std::string> messages;
};

class UrdfReader {
 public:
  UrdfReader(std::string_view text, const std::string& path) : path_(path) {
    const config_detail::UrdfLines lines = config_detail::lint_urdf(text, path);
    link_lines_ = lines.link;
    joint_lines_ = lines.joint;
    robot_line_ = lines.robot;
    parse(std::string(text));
  }

  // urdfdom links children by shared_ptr: break those edges so that no
  // unforeseen cycle outlives the reader.
  ~UrdfReader() {
    if (!model_) return;
    for (auto& [name, l] : model_->links_)
      if (l) l->child_links.clear();
  }
  UrdfReader(const UrdfReader&) = delete;
  UrdfReader& operator=(const UrdfReader&) = delete;

  config_detail::UrdfModel model() {
    check_inertials();
    config_detail::UrdfModel out;
    Robot& robot = out.robot;
    robot.name = model_->getName();
    root_ = model_->getRoot();
    if (!root_) fail(0, "URDF", "no root link");
    for (int i = 0; i < 3; ++i) read_chain(i, robot.chain[static_cast<std::size_t>(i)]);
    read_platform(robot);
    check_masses_are_modelled();
    check_closure(robot);
    out.rail_velocity = rail_velocity_;
    out.rail_line = rail_line_;
    return out;
  }

 private:
  struct Frame {
    Vec3 p = Vec3::Zero();
    Mat3 R = Mat3::Identity();
  };

  [[noreturn]] void fail(int line, const std::string& where, const std::string& what) const {
    throw ConfigError(path_, line, where, what);
  }
  [[noreturn]] void fail_link(const std::string& name, const std::string& what) const {
    fail(line_of(link_lines_, name), "link '" + name + "'", what);
  }
  [[noreturn]] void fail_joint(const std::string& name, const std::string& what) const {
    fail(line_of(joint_lines_, name), "joint '" + name + "'", what);
  }
  static int line_of(const std::map<std::string, int>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? 0 : it->second;
  }

  void parse(const std::string& xml) {
    static std::mutex console_mutex;  // console_bridge's handler is process-wide
    const std::lock_guard lock(console_mutex);
    Collector collector;
    const console_bridge::LogLevel level = console_bridge::getLogLevel();
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
    console_bridge::useOutputHandler(&collector);
    std::string exception;
    try {
      model_ = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      exception = e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(level);
    if (model_) return;
    if (!exception.empty()) collector.messages.push_back(exception);
    std::string what = "rejected by urdfdom";
    for (const std::string& m : collector.messages) what += (&m == &collector.messages[0] ? ": " : "; ") + m;
    // Point at the first element urdfdom names as "[name]".
    for (const std::string& m : collector.messages) {
      for (std::size_t a = m.find('['); a != std::string::npos; a = m.find('[', a + 1)) {
        const std::size_t b = m.find(']', a);
        if (b == std::string::npos) break;
        const std::string name = m.substr(a + 1, b - a - 1);
        if (link_lines_.count(name)) fail(link_lines_.at(name), "link '" + name + "'", what);
        if (joint_lines_.count(name)) fail(joint_lines_.at(name), "joint '" + name + "'", what);
      }
    }
    fail(robot_line_, "URDF", what);
  }

  Frame origin(const urdf::Joint& j) const {
    const urdf::Pose& o = j.parent_to_joint_origin_transform;
    Frame f;
    f.p = Vec3(o.position.x, o.position.y, o.position.z);
    Eigen::Quaterniond q(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
    if (!f.p.allFinite() || !q.coeffs().allFinite() || q.norm() < 0.5)
      fail_joint(j.name, "<origin> is not a finite pose");
    f.R = q.normalized().toRotationMatrix();
    return f;
  }

  static Vec3 vec(const urdf::Vector3& v) { return Vec3(v.x, v.y, v.z); }

  urdf::LinkConstSharedPtr link(const std::string& name) const { return model_->getLink(name); }

  static std::string type_name(int type) {
    switch (type) {
      case urdf::Joint::REVOLUTE: return "revolute";
      case urdf::Joint::CONTINUOUS: return "continuous";
      case urdf::Joint::PRISMATIC: return "prismatic";
      case urdf::Joint::FLOATING: return "floating";
      case urdf::Joint::PLANAR: return "planar";
      case urdf::Joint::FIXED: return "fixed";
      default: return "unknown";
    }
  }
  static bool rotates(const urdf::Joint& j) {
    return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS;
  }

  // Every <inertial> is a real body: finite mass > 0, inertia positive definite.
  void check_inertials() const {
    for (const auto& [name, l] : model_->links_) {
      if (!l || !l->inertial) continue;
      const urdf::Inertial& in = *l->inertial;
      if (!std::isfinite(in.mass)) fail_link(name, "mass is not a finite number");
      if (in.mass <= 0)
        fail_link(name, "mass must be > 0 (got " + num(in.mass) +
                            "); a massless frame has no <inertial>");
      Mat3 I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      if (!I.allFinite()) fail_link(name, "inertia has a non-finite entry");
      const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
      if (!(ev.minCoeff() > 0))
        fail_link(name, "inertia is not positive definite (eigenvalues " + vec_g4(ev) + ")");
      const urdf::Pose& o = in.origin;
      if (!Vec3(o.position.x, o.position.y, o.position.z).allFinite())
        fail_link(name, "inertial <origin> is not finite");
    }
  }

  double mass_of(const std::string& name, const std::string& role) const {
    const auto l = link(name);
    if (!l->inertial)
      fail_link(name, "missing mass: the " + role + " needs an <inertial> with a <mass>");
    return l->inertial->mass;
  }

  // Chain i: its rail (prismatic, from the root), the slider's universal
  // joint, the link and its loop-closure frame.
  void read_chain(int i, Chain& ch) {
    const std::string n = std::to_string(i + 1);
    const Frame rail_frame = read_rail(i, ch);
    const std::string slider = model_->getJoint("rail_" + n)->child_link_name;
    read_universal_joint(n, slider, rail_frame, ch);
    read_link(n, ch);
  }

  // The rail: direction, travel, speed limit, the slider's mass; its frame.
  Frame read_rail(int i, Chain& ch) {
    const std::string n = std::to_string(i + 1);
    const std::string rail_name = "rail_" + n;
    const auto rail = model_->getJoint(rail_name);
    if (!rail) {
      std::string found;
      for (const auto& [jn, j] : model_->joints_)
        if (j && j->type == urdf::Joint::PRISMATIC) found += (found.empty() ? "" : ", ") + jn;
      fail(robot_line_, "joint '" + rail_name + "'",
           "three rails not found: lindelta needs prismatic joints rail_1, rail_2, rail_3 "
           "from the root link (prismatic joints found: " + (found.empty() ? "none" : found) + ")");
    }
    if (rail->type != urdf::Joint::PRISMATIC)
      fail_joint(rail_name, "a rail must be prismatic (is " + type_name(rail->type) + ")");
    if (rail->parent_link_name != root_->name)
      fail_joint(rail_name, "a rail must hang from the root link '" + root_->name +
                                "' (its parent is '" + rail->parent_link_name + "')");
    const Frame fr = origin(*rail);
    const Vec3 axis = vec(rail->axis);
    if (!axis.allFinite()) fail_joint(rail_name, "<axis> is not finite");
    if (!(axis.norm() > 1e-9)) fail_joint(rail_name, "rail <axis> has zero length");
    ch.s = fr.R * axis.normalized();
    if (!rail->limits) fail_joint(rail_name, "missing <limit> (the rail travel)");
    ch.d_min = rail->limits->lower;
    ch.d_max = rail->limits->upper;
    if (!std::isfinite(ch.d_min) || !std::isfinite(ch.d_max) || !(ch.d_min < ch.d_max))
      fail_joint(rail_name, "<limit> needs finite lower < upper (got " + num(ch.d_min) + ", " +
                                num(ch.d_max) + ")");
    if (!(rail->limits->velocity > 0) || !std::isfinite(rail->limits->velocity))
      fail_joint(rail_name, "<limit> velocity must be > 0 (got " + num(rail->limits->velocity) + ")");
    rail_velocity_[static_cast<std::size_t>(i)] = rail->limits->velocity;
    rail_line_[static_cast<std::size_t>(i)] = line_of(joint_lines_, rail_name);
    const std::string slider = rail->child_link_name;
    ch.m_s = mass_of(slider, "slider of " + rail_name);
    bodies_.push_back(slider);
    return fr;
  }

  // link_i hangs from the slider by a universal joint: two revolute joints,
  // the second at the first's origin (their axes intersect at F_i).
  void read_universal_joint(const std::string& n, const std::string& slider, const Frame& fr, Chain& ch) {
    const std::string rail_name = "rail_" + n, link_name = "link_" + n;
    const auto lk = link(link_name);
    if (!lk) fail(robot_line_, "link '" + link_name + "'", "missing: the link (parallelogram) of chain " + n);
    const auto j2 = lk->parent_joint;
    if (!j2 || !rotates(*j2))
      fail_link(link_name, "must hang from its slider by a universal joint (two revolute "
                           "joints); its parent joint is " +
                               (j2 ? "'" + j2->name + "' (" + type_name(j2->type) + ")" : std::string("none")));
    const Frame f2 = origin(*j2);
    if (f2.p.norm() > 1e-12)
      fail_joint(j2->name, "origin xyz must be 0 so the two axes of the universal joint "
                           "intersect (got " + vec_str(f2.p) + ")");
    const std::string cross = j2->parent_link_name;
    const auto j1 = link(cross)->parent_joint;
    if (!j1 || !rotates(*j1) || j1->parent_link_name != slider)
      fail_link(link_name, "the universal joint must join it to '" + slider + "' (the child of " +
                               rail_name + ") through two revolute joints; found '" + cross +
                               "' hanging from " + (j1 ? "'" + j1->parent_link_name + "'" : std::string("nothing")));
    if (link(cross)->inertial)
      fail_link(cross, "the universal-joint cross must be massless (fold its mass into '" + slider + "')");
    const Frame f1 = origin(*j1);
    const Vec3 a1 = f1.R * vec(j1->axis), a2 = f1.R * f2.R * vec(j2->axis);
    if (!(a1.cross(a2).norm() > 1e-6 * a1.norm() * a2.norm()))
      fail_joint(j2->name, "its axis is parallel to that of '" + j1->name + "': not a universal joint");
    ch.f0 = fr.p + fr.R * f1.p;
    if (!ch.f0.allFinite()) fail_joint(rail_name, "slider joint centre is not finite");
  }

  // The link: its mass at mid-length, and the loop-closure frame at its
  // platform end, whose distance is l_i.
  void read_link(const std::string& n, Chain& ch) {
    const std::string link_name = "link_" + n;
    const auto lk = link(link_name);
    const std::string tip_name = link_name + "_tip";
    const auto tip = link(tip_name);
    if (!tip)
      fail(line_of(link_lines_, link_name), "link '" + tip_name + "'",
           "missing loop-closure frame: a frame fixed to '" + link_name +
               "' at its platform-end joint centre");
    if (!tip->parent_joint || tip->parent_joint->type != urdf::Joint::FIXED ||
        tip->parent_joint->parent_link_name != link_name)
      fail_link(tip_name, "loop-closure frame must be fixed to '" + link_name + "'");
    const Vec3 tip_p = origin(*tip->parent_joint).p;
    ch.l = tip_p.norm();
    if (!(ch.l > 1e-6)) fail_link(tip_name, "link length (distance from '" + link_name + "') is zero");
    ch.m_l = mass_of(link_name, "link of chain " + n);
    bodies_.push_back(link_name);
    // The model puts the link's centre of mass at mid-length: the inertial and
    // the frames must agree on where the link ends.
    const urdf::Pose& c = lk->inertial->origin;
    const Vec3 com(c.position.x, c.position.y, c.position.z);
    if ((com - 0.5 * tip_p).norm() > 1e-6)
      fail_link(link_name, "centre of mass at " + vec_str(com) + " is not at mid-length of the " +
                               num(ch.l) + " m between its joint frames (expected " +
                               vec_str(0.5 * tip_p) + ", from '" + tip_name + "')");
  }

  void read_platform(Robot& robot) {
    const auto pl = link("platform");
    if (!pl) fail(robot_line_, "link 'platform'", "missing: the moving platform");
    const auto pj = pl->parent_joint;
    if (!pj || pj->type != urdf::Joint::FLOATING || pj->parent_link_name != root_->name)
      fail_link("platform", "must be joined to the root link '" + root_->name +
                                "' by a floating joint (it only translates)");
    const Frame fp = origin(*pj);
    robot.m_p = mass_of("platform", "platform");
    bodies_.push_back("platform");
    for (int i = 0; i < 3; ++i) {
      const std::string name = "platform_joint_" + std::to_string(i + 1);
      const auto f = link(name);
      if (!f)
        fail(line_of(link_lines_, "platform"), "link '" + name + "'",
             "missing loop-closure frame: a frame fixed to 'platform' at the joint centre "
             "where link_" + std::to_string(i + 1) + "_tip meets it");
      if (!f->parent_joint || f->parent_joint->type != urdf::Joint::FIXED ||
          f->parent_joint->parent_link_name != "platform")
        fail_link(name, "loop-closure frame must be fixed to 'platform'");
      robot.chain[static_cast<std::size_t>(i)].b = fp.R * origin(*f->parent_joint).p;
    }
  }

  // Mass the model cannot carry is an error: only the bodies read above, or
  // links fixed to the base (they never move), may have an <inertial>.
  void check_masses_are_modelled() const {
    for (const auto& [name, l] : model_->links_) {
      if (!l || !l->inertial) continue;
      if (std::find(bodies_.begin(), bodies_.end(), name) != bodies_.end()) continue;
      urdf::LinkConstSharedPtr k = l;
      for (std::size_t hop = 0; hop <= model_->links_.size() && k->parent_joint &&
                                k->parent_joint->type == urdf::Joint::FIXED;
           ++hop)
        k = link(k->parent_joint->parent_link_name);
      if (k && k->name == root_->name) continue;
      fail_link(name, "has a mass but is none of the model's bodies (slider, link_i, platform, "
                      "or fixed to the base): remove its <inertial> or fold its mass into one");
    }
  }

  // The link lengths must close the loops: at mid-travel the three spheres
  // around the sliders must meet in the working assembly mode.
  void check_closure(const Robot& robot) const {
    Vec3 d;
    for (int i = 0; i < 3; ++i)
      d[i] = 0.5 * (robot.chain[static_cast<std::size_t>(i)].d_min + robot.chain[static_cast<std::size_t>(i)].d_max);
    Data data;
    if (forward_kinematics(robot, data, d) == Status::Ok) return;
    std::string ls;
    for (const Chain& ch : robot.chain) ls += (ls.empty() ? "" : ", ") + num(ch.l);
    // Point at the length that differs most from the median of the three.
    std::array<double, 3> l{robot.chain[0].l, robot.chain[1].l, robot.chain[2].l};
    std::array<double, 3> sorted = l;
    std::sort(sorted.begin(), sorted.end());
    int odd = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(l[static_cast<std::size_t>(i)] - sorted[1]) >
          std::abs(l[static_cast<std::size_t>(odd)] - sorted[1]))
        odd = i;
    const std::string tip = "link_" + std::to_string(odd + 1) + "_tip";
    fail(line_of(joint_lines_, tip + "_joint") ? line_of(joint_lines_, tip + "_joint") : line_of(link_lines_, tip),
         "link '" + tip + "'",
         "link lengths " + ls + " m (from the link_i_tip frames) do not close the loops with the "
         "rail and platform frames: at mid-travel d = (" + vec_str(d) +
             ") no platform position meets all three links below the sliders");
  }

  std::string path_;
  urdf::ModelInterfaceSharedPtr model_;
  urdf::LinkConstSharedPtr root_;
  std::map<std::string, int> link_lines_, joint_lines_;
  int robot_line_ = 0;
  std::vector<std::string> bodies_;
  std::array<double, 3> rail_velocity_{};
  std::array<int, 3> rail_line_{};
};

}  // namespace

namespace config_detail {
UrdfModel read_urdf(std::string_view xml_text, const std::string& path) {
  return UrdfReader(xml_text, path).model();
}
UrdfModel read_urdf_file(const std::string& path) {
  return read_urdf(read_text(path, kMaxUrdfBytes), path);
}
}  // namespace config_detail

Robot parse_urdf(std::string_view xml_text, const std::string& path) {
  return config_detail::read_urdf(xml_text, path).robot;
}

Robot load_urdf(const std::string& path) { return config_detail::read_urdf_file(path).robot; }

}  // namespace lindelta
