// URDF to SpatialChain. urdfdom parses the XML and builds the link tree; this file walks the path
// from the tip link up to the base link, checks every joint and inertial on it, and lumps each
// moving joint's child link with the links fixed to it into one rigid body.
#include "problems/model/urdf.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>  // urdfdom's own XML parser, for the line of an XML error
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "problems/io/json_input.hpp"

namespace rrb {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Collects urdfdom's console_bridge messages instead of printing them, for the error line.
class Capture final : public console_bridge::OutputHandler {
 public:
  Capture() : previous_(console_bridge::getOutputHandler()) { console_bridge::useOutputHandler(this); }
  ~Capture() override { console_bridge::useOutputHandler(previous_); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;

 private:
  console_bridge::OutputHandler* previous_;
};

// A rigid transform: x_parent = R x_child + p.
struct Transform {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Transform operator*(const Transform& o) const { return {R * o.R, p + R * o.p}; }
};

Transform to_transform(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Transform t;
  t.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.p = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// Mass, first moment and inertia about the body origin, summed over the links of one body.
struct Lump {
  double m = 0.0;
  Vector3d mc = Vector3d::Zero();
  Matrix3d I_origin = Matrix3d::Zero();
  int inertials = 0;
};

// Adds link `link`'s inertial, placed at T in the body frame, after checking it.
void add_inertial(const std::string& file, const urdf::Link& link, const Transform& T, Lump& lump) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link " + link.name;
  if (!std::isfinite(in.mass) || in.mass <= 0.0) throw InputError(file, where, "a mass > 0", num(in.mass));
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) throw InputError(file, where, "a finite inertia tensor", "a non-finite entry");
  // Principal moments: positive, and each at most the sum of the other two (any real body).
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  if (l[0] <= 0.0)
    throw InputError(file, where, "a positive definite inertia tensor",
                     "principal moments " + num(l[0]) + ", " + num(l[1]) + ", " + num(l[2]));
  const double tol = 1e-12 * l.sum();
  if (l[0] + l[1] < l[2] - tol)
    throw InputError(file, where, "principal moments with A + B >= C (triangle inequality)",
                     num(l[0]) + " + " + num(l[1]) + " < " + num(l[2]));
  const Transform inertial_frame = T * to_transform(in.origin);
  const Vector3d c = inertial_frame.p;
  const Matrix3d Ib = inertial_frame.R * I * inertial_frame.R.transpose();
  lump.m += in.mass;
  lump.mc += in.mass * c;
  // Parallel axes to the body origin: I_O = I_c + m (|c|^2 1 - c c^T).
  lump.I_origin += Ib + in.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  ++lump.inertials;
}

// Adds `link` and, recursively, every link fixed to it, except along the joint `skip` (the path's).
void add_fixed_subtree(const std::string& file, const urdf::Link& link, const Transform& T, const urdf::Joint* skip,
                       Lump& lump) {
  add_inertial(file, link, T, lump);
  for (std::size_t k = 0; k < link.child_joints.size(); ++k) {
    const urdf::Joint& j = *link.child_joints[k];
    if (&j == skip || j.type != urdf::Joint::FIXED) continue;
    add_fixed_subtree(file, *link.child_links[k], T * to_transform(j.parent_to_joint_origin_transform), nullptr, lump);
  }
}

// Mass, centre of mass and inertia about it from the lumped sums.
void finish_body(const Lump& lump, SpatialBody& b) {
  b.mass = lump.m;
  b.com = lump.mc / lump.m;
  b.inertia = lump.I_origin - lump.m * (b.com.squaredNorm() * Matrix3d::Identity() - b.com * b.com.transpose());
  b.inertia = 0.5 * (b.inertia + b.inertia.transpose()).eval();
}

// A rotation Q with Q e_z = k (k unit), exact for k = +-z.
Matrix3d rotation_to_axis(const Vector3d& k) {
  if (k == Vector3d::UnitZ()) return Matrix3d::Identity();
  if (k == -Vector3d::UnitZ()) return Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), k).toRotationMatrix();
}

std::string joint_kind(int type) {
  switch (type) {
    case urdf::Joint::FLOATING:
      return "a floating joint";
    case urdf::Joint::PLANAR:
      return "a planar joint";
    default:
      return "a joint of unknown type";
  }
}

// "joint X" or "link X" from urdfdom's message when it names one, else the document.
std::string pointer_from_message(const std::string& msg) {
  static const std::regex named(R"(\b(joint|link)[^\[]{0,40}\[([^\]]+)\])", std::regex::icase);
  std::smatch m;
  if (std::regex_search(msg, m, named)) {
    std::string kind = m[1].str();
    for (char& ch : kind) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return kind + " " + m[2].str();
  }
  return "(document)";
}

std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

// urdfdom links hold their children by shared pointer: a joint loop (a link that is its own child,
// which urdfdom accepts) makes a cycle that would never be freed. Clearing the child lists when the
// model is dropped breaks any cycle, whether or not the document was refused.
struct BreakLinkCycles {
  const urdf::ModelInterfaceSharedPtr& model;
  ~BreakLinkCycles() {
    if (!model) return;
    for (auto& [name, link] : model->links_) {
      if (!link) continue;
      link->child_links.clear();
      link->child_joints.clear();
    }
  }
};

}  // namespace

SpatialChain parse_urdf_chain(const std::string& xml, const std::string& file, const std::string& base_link,
                              const std::string& tip_link, const Vector3d& tip_offset, const Vector3d& gravity) {
  urdf::ModelInterfaceSharedPtr model;
  const BreakLinkCycles break_cycles{model};
  {
    Capture capture;
    model = urdf::parseURDF(xml);
    if (!model) {
      std::string msg = capture.first_error.empty() ? "unreadable URDF" : one_line(capture.first_error);
      // urdfdom's message has no line: ask the same XML parser for it.
      TiXmlDocument doc;
      doc.Parse(xml.c_str());
      if (doc.Error()) msg = "an XML error at line " + std::to_string(doc.ErrorRow()) + ": " + doc.ErrorDesc();
      throw InputError(file, pointer_from_message(msg), "a valid URDF document", msg);
    }
  }
  const urdf::LinkConstSharedPtr base = model->getLink(base_link);
  if (!base) throw InputError(file, "link " + base_link, "the base link in the model", "no such link");
  const urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!tip) throw InputError(file, "link " + tip_link, "the tip link in the model", "no such link");

  // The joints from the base to the tip, found by walking up from the tip.
  // A walk longer than the model's joints has gone round a loop (a joint whose parent is below its
  // child, which urdfdom lets through): refused, where it would otherwise never end.
  std::vector<const urdf::Joint*> path;
  for (const urdf::Link* l = tip.get(); l != base.get();) {
    if (!l->parent_joint)
      throw InputError(file, "link " + tip_link, "a link below link " + base_link,
                       "a link in another branch of the tree");
    if (path.size() >= model->joints_.size())
      throw InputError(file, "joint " + l->parent_joint->name, "a tree of links",
                       "a loop of joints back to link " + l->name);
    path.insert(path.begin(), l->parent_joint.get());
    const urdf::Link* parent = model->getLink(l->parent_joint->parent_link_name).get();
    if (!parent)
      throw InputError(file, "joint " + l->parent_joint->name, "a parent link in the model",
                       "no link named " + l->parent_joint->parent_link_name);
    l = parent;
  }

  SpatialChain c;
  c.gravity = gravity;
  std::vector<double> qmin, qmax, effort;
  bool in_base = true;  // links fixed to the base do not move: their inertials are not needed
  Transform T;          // the current link's frame in the current body's frame
  Lump lump;
  std::string body_link;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const urdf::Joint& j = *path[k];
    const urdf::Link& child = *model->getLink(j.child_link_name);
    const urdf::Joint* next = k + 1 < path.size() ? path[k + 1] : nullptr;
    const std::string where = "joint " + j.name;
    const Transform origin = T * to_transform(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      T = origin;
      if (!in_base) add_fixed_subtree(file, child, T, next, lump);
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC)
      throw InputError(file, where, "a revolute, continuous, prismatic or fixed joint", joint_kind(j.type));
    const Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9)
      throw InputError(file, where, "a non-zero axis", num(axis.x()) + " " + num(axis.y()) + " " + num(axis.z()));
    if (!j.limits) throw InputError(file, where, "a limit element with an effort", "none");
    if (!std::isfinite(j.limits->effort) || j.limits->effort <= 0.0)
      throw InputError(file, where, "an effort limit > 0", num(j.limits->effort));
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    if (j.type != urdf::Joint::CONTINUOUS) {
      lo = j.limits->lower;
      hi = j.limits->upper;
      if (!(lo <= hi)) throw InputError(file, where, "position limits lower <= upper", num(lo) + " > " + num(hi));
    }
    if (!in_base) {
      if (lump.inertials == 0) throw InputError(file, "link " + body_link, "an inertial on the moving body", "none");
      finish_body(lump, c.bodies.back());
    }
    in_base = false;
    // The joint frame turned so that its z axis is the joint axis; the link frame is then Q^T in
    // the body frame (R_link = R_body Q^T).
    const Matrix3d Q = rotation_to_axis(axis.normalized());
    SpatialBody b;
    b.type = j.type == urdf::Joint::PRISMATIC ? SpatialJointType::prismatic : SpatialJointType::revolute;
    b.E = origin.R * Q;
    mark_signed_permutation(b);  // exact 0 and +-1 entries when E is a signed permutation
    b.r = origin.p;
    c.bodies.push_back(b);
    c.joint_names.push_back(j.name);
    qmin.push_back(lo);
    qmax.push_back(hi);
    effort.push_back(j.limits->effort);
    T = Transform{Q.transpose(), Vector3d::Zero()};
    lump = Lump{};
    body_link = child.name;
    add_fixed_subtree(file, child, T, next, lump);
  }
  if (c.bodies.empty())
    throw InputError(file, "link " + tip_link, "a link moved by a joint below link " + base_link,
                     "no moving joint between them");
  if (lump.inertials == 0) throw InputError(file, "link " + body_link, "an inertial on the moving body", "none");
  finish_body(lump, c.bodies.back());
  c.tip_E = T.R;
  c.tip_r = T.p + T.R * tip_offset;
  const auto n = static_cast<Eigen::Index>(c.bodies.size());
  c.q_min = Eigen::Map<const Eigen::VectorXd>(qmin.data(), n);
  c.q_max = Eigen::Map<const Eigen::VectorXd>(qmax.data(), n);
  c.tau_max = Eigen::Map<const Eigen::VectorXd>(effort.data(), n);
  c.tau_min = -c.tau_max;
  return c;
}

SpatialChain read_urdf_chain(const std::string& file, const std::string& base_link, const std::string& tip_link,
                             const Vector3d& tip_offset, const Vector3d& gravity) {
  return parse_urdf_chain(read_input_file(file), file, base_link, tip_link, tip_offset, gravity);
}

}  // namespace rrb
