#include "problems/io/problem_file.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "problems/io/json_input.hpp"
#include "problems/io/text.hpp"
#include "problems/model/urdf.hpp"
#include "problems/path/orientation.hpp"

namespace rrb {
namespace {

constexpr double kTimeTolerance = 1e-9;        // s, for matching segment ends and durations
constexpr double kContinuityTolerance = 1e-6;  // m and m/s, position and velocity at segment joins

std::string fmt(double v) { return format_number(v, 10); }

std::string fmt(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "(";  // (built in steps: GCC 12 warns falsely on "(" + string under -O3)
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += fmt(v[i]);
  }
  return s + ")";
}

PlanarChain parse_planar_chain(const JsonField& r) {
  r.only_keys({"type", "gravity", "links", "tau_max", "tau_min", "note"});
  PlanarChain c;
  if (const auto g = r.find("gravity")) c.gravity = g->vector(2);
  const JsonField links = r.at("links");
  if (links.size() < 2 || links.size() > static_cast<std::size_t>(kMaxLinks))
    links.fail("an array of 2 to " + std::to_string(kMaxLinks) + " links (a redundant planar arm)");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const JsonField l = links.at(i);
    l.only_keys({"mass", "length", "com", "inertia"});
    Link link;
    link.mass = l.at("mass").positive();
    link.length = l.at("length").positive();
    link.com = l.at("com").number();
    link.inertia = l.at("inertia").non_negative();
    c.links.push_back(link);
  }
  const int n = c.dof();
  const JsonField tmax = r.at("tau_max");
  c.tau_max = tmax.vector(n);
  for (int i = 0; i < n; ++i) tmax.at(static_cast<std::size_t>(i)).positive();
  if (const auto tmin = r.find("tau_min")) {
    c.tau_min = tmin->vector(n);
    for (int i = 0; i < n; ++i)
      if (!(c.tau_min[i] < 0.0)) tmin->at(static_cast<std::size_t>(i)).fail("a negative number");
  } else {
    c.tau_min = -c.tau_max;
  }
  return c;
}

// {"type": "urdf", "file", "base", "tip", "tip_offset", "gravity"}: the chain from the base link to
// the tip link of a URDF file named relative to the problem file.
SpatialChain parse_urdf_robot(const JsonField& r, const std::string& problem_file) {
  r.only_keys({"type", "file", "base", "tip", "tip_offset", "gravity", "note"});
  const std::string name = r.at("file").string();
  if (name.empty()) r.at("file").fail("a URDF file name", "an empty string");
  const std::filesystem::path file = std::filesystem::path(problem_file).parent_path() / name;
  const Eigen::Vector3d offset =
      r.has("tip_offset") ? Eigen::Vector3d(r.at("tip_offset").vector(3)) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d gravity =
      r.has("gravity") ? Eigen::Vector3d(r.at("gravity").vector(3)) : Eigen::Vector3d::Zero();
  const std::string base = r.at("base").string(), tip = r.at("tip").string();
  return read_urdf_chain(file.string(), base, tip, offset, gravity);
}

Robot parse_robot(const JsonField& r, const std::string& problem_file) {
  const JsonField type = r.at("type");
  const std::string t = type.string();
  if (t == "planar-chain") return parse_planar_chain(r);
  if (t == "urdf") return parse_urdf_robot(r, problem_file);
  type.fail("\"planar-chain\" or \"urdf\"");
}

// "task": what the tip follows. A planar chain's task is its point in the plane; a spatial arm's
// is "position" (its point in space, the default).
TaskKind parse_task(const JsonField& root, const Robot& robot) {
  const auto f = root.find("task");
  if (robot.planar()) {
    if (f && f->string() != "position") f->fail("\"position\" (a planar chain's only task)");
    return TaskKind::planar_position;
  }
  if (!f || f->string() == "position") return TaskKind::position;
  if (f->string() == "pose") return TaskKind::pose;
  f->fail("\"position\" or \"pose\"");
}

// A "segments" array of a path or an orientation: 1 to kMaxSegments objects, each read by
// read(segment, index) into a Segment with t0 < t1, each starting where the one before ends.
template <class Segment, class Read>
std::vector<Segment> read_segments(const JsonField& segs, Read read) {
  if (segs.size() == 0 || segs.size() > kMaxSegments)
    segs.fail("a non-empty array of at most " + std::to_string(kMaxSegments) + " segments");
  std::vector<Segment> v;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const JsonField s = segs.at(k);
    Segment seg = read(s, k);
    if (!(seg.t1 > seg.t0)) s.at("t1").fail("a time after t0 = " + fmt(seg.t0), fmt(seg.t1));
    if (k > 0 && std::abs(seg.t0 - v.back().t1) > kTimeTolerance)
      s.at("t0").fail("the previous segment's end t1 = " + fmt(v.back().t1) + " (segments must be contiguous)",
                      fmt(seg.t0));
    v.push_back(std::move(seg));
  }
  return v;
}

// "rpy": roll, pitch, yaw (rad) about fixed x, y, z, as URDF writes them: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d parse_rpy(const JsonField& f) {
  const Eigen::VectorXd a = f.vector(3);
  return (Eigen::AngleAxisd(a[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// "orientation" of a pose task: {"type": "constant", "rpy"} or {"type": "axis", "rpy" (at the
// start), "axis" (a unit world vector), "segments": [{"t0", "t1", "angle": [coefficients]}]}, the
// angle about the axis a piecewise polynomial in absolute time, continuous with its rate at joins,
// from 0 to the duration.
std::shared_ptr<const OrientationPath> parse_orientation(const JsonField& o, double duration) {
  const JsonField type_field = o.at("type");
  const std::string type = type_field.string();
  if (type == "constant") {
    o.only_keys({"type", "rpy", "note"});
    return std::make_shared<OrientationPath>(parse_rpy(o.at("rpy")));
  }
  if (type != "axis") type_field.fail("\"constant\" or \"axis\"");
  o.only_keys({"type", "rpy", "axis", "segments", "note"});
  const Eigen::Vector3d axis = o.at("axis").vector(3);
  if (std::abs(axis.norm() - 1.0) > 1e-9) o.at("axis").fail("a unit vector", "|axis| = " + fmt(axis.norm()));
  const JsonField segs = o.at("segments");
  std::vector<OrientationPath::Segment> v =
      read_segments<OrientationPath::Segment>(segs, [](const JsonField& s, std::size_t k) {
        s.only_keys({"t0", "t1", "angle"});
        OrientationPath::Segment seg{s.at("t0").number(), s.at("t1").number(), s.at("angle").numbers()};
        if (seg.angle.size() > kMaxCoefficients)
          s.at("angle").fail("at most " + std::to_string(kMaxCoefficients) + " coefficients",
                             std::to_string(seg.angle.size()) + " coefficients");
        if (k == 0 && std::abs(seg.t0) > kTimeTolerance) s.at("t0").fail("0 (the start of the problem)", fmt(seg.t0));
        return seg;
      });
  if (v.back().t1 < duration - kTimeTolerance)
    segs.at(v.size() - 1).at("t1").fail("the duration " + fmt(duration) + " or later", fmt(v.back().t1));
  // Angle and rate continuous at each join (the angular acceleration may jump).
  for (std::size_t k = 1; k < v.size(); ++k) {
    Eigen::Matrix3d Ra, Rb;
    Eigen::Vector3d wa, wb, unused;
    OrientationPath({}, axis, {v[k - 1]}).eval(v[k].t0, 0, Ra, wa, unused);
    OrientationPath({}, axis, {v[k]}).eval(v[k].t0, 0, Rb, wb, unused);
    if (rotation_angle_between(Ra, Rb) > kContinuityTolerance)
      segs.at(k).fail("an angle at t0 equal to the previous segment's end",
                      "a jump of " + fmt(rotation_angle_between(Ra, Rb)) + " rad");
    if ((wa - wb).norm() > kContinuityTolerance)
      segs.at(k).fail("an angular rate at t0 equal to the previous segment's end",
                      "a jump of " + fmt((wa - wb).norm()) + " rad/s");
  }
  return std::make_shared<OrientationPath>(parse_rpy(o.at("rpy")), axis, std::move(v));
}

TimeLaw parse_time_law(const JsonField& f) {
  const std::string s = f.string();
  if (s == "quintic") return TimeLaw::quintic;
  if (s == "bang-bang") return TimeLaw::bang_bang;
  f.fail("\"quintic\" or \"bang-bang\"");
}

// Times of a line or circle: "t0" (default 0) and "t1" (default the problem's duration).
std::pair<double, double> parse_span(const JsonField& p, double duration) {
  const double t0 = p.has("t0") ? p.at("t0").number() : 0.0;
  const double t1 = p.has("t1") ? p.at("t1").number() : duration;
  if (!(t1 > t0)) (p.has("t1") ? p.at("t1") : p).fail("t1 > t0 = " + fmt(t0), fmt(t1));
  return {t0, t1};
}

std::shared_ptr<const Path> parse_path(const JsonField& p, double duration, int dim) {
  const JsonField type_field = p.at("type");
  const std::string type = type_field.string();
  if (type == "piecewise-polynomial") {
    p.only_keys({"type", "segments", "note"});
    const JsonField segs = p.at("segments");
    std::vector<PiecewisePolynomialPath::Segment> v =
        read_segments<PiecewisePolynomialPath::Segment>(segs, [dim](const JsonField& s, std::size_t) {
          if (dim == 2)
            s.only_keys({"t0", "t1", "x", "y"});
          else
            s.only_keys({"t0", "t1", "x", "y", "z"});
          PiecewisePolynomialPath::Segment seg{
              s.at("t0").number(), s.at("t1").number(), s.at("x").numbers(), s.at("y").numbers(), {}};
          if (dim == 3) seg.z = s.at("z").numbers();
          for (const char* axis : {"x", "y", "z"})
            if (s.has(axis) && s.at(axis).size() > kMaxCoefficients)
              s.at(axis).fail("at most " + std::to_string(kMaxCoefficients) + " coefficients (degree " +
                                  std::to_string(kMaxCoefficients - 1) + ")",
                              std::to_string(s.at(axis).size()) + " coefficients");
          return seg;
        });
    // Position and velocity must be continuous at each join; acceleration may jump.
    for (std::size_t k = 1; k < v.size(); ++k) {
      const PiecewisePolynomialPath one({v[k - 1]}), two({v[k]});
      const PathPoint a = one.eval(v[k].t0, 0), b = two.eval(v[k].t0, 0);
      if ((a.x - b.x).norm() > kContinuityTolerance)
        segs.at(k).fail("a position at t0 equal to the previous segment's end " + fmt(a.x), fmt(b.x));
      if ((a.xd - b.xd).norm() > kContinuityTolerance)
        segs.at(k).fail("a velocity at t0 equal to the previous segment's end " + fmt(a.xd), fmt(b.xd));
    }
    return std::make_shared<PiecewisePolynomialPath>(std::move(v));
  }
  if (type == "line") {
    p.only_keys({"type", "start", "end", "law", "t0", "t1", "note"});
    const auto [t0, t1] = parse_span(p, duration);
    const TimeLaw law = p.has("law") ? parse_time_law(p.at("law")) : TimeLaw::quintic;
    return std::make_shared<StraightLinePath>(p.at("start").vector(dim), p.at("end").vector(dim), law, t0, t1);
  }
  if (type == "circle") {
    if (dim == 2)
      p.only_keys(
          {"type", "centre", "radius", "start_angle_deg", "start_angle", "revolutions", "law", "t0", "t1", "note"});
    else
      p.only_keys({"type", "centre", "u", "v", "radius", "start_angle_deg", "start_angle", "revolutions", "law", "ramp",
                   "t0", "t1", "note"});
    const auto [t0, t1] = parse_span(p, duration);
    double a0 = 0.0;
    if (p.has("start_angle_deg") && p.has("start_angle"))
      p.fail("one of start_angle (rad) and start_angle_deg", "both");
    if (p.has("start_angle")) a0 = p.at("start_angle").number();
    if (p.has("start_angle_deg")) a0 = p.at("start_angle_deg").number() * std::numbers::pi / 180.0;
    TimeLaw law = TimeLaw::quintic;
    if (const auto l = p.find("law")) {
      const std::string s = l->string();
      if (s == "constant")
        law = TimeLaw::constant;
      else if (s == "smooth-start" && dim == 3)
        law = TimeLaw::smooth_start;
      else if (s != "quintic")
        l->fail(dim == 3 ? "\"quintic\", \"constant\" or \"smooth-start\"" : "\"quintic\" or \"constant\"");
    }
    // smooth-start: the ramp time (s), inside the circle's span.
    double ramp = 0.0;
    if (law == TimeLaw::smooth_start) {
      ramp = p.at("ramp").positive();
      if (!(ramp < t1 - t0)) p.at("ramp").fail("a ramp shorter than the circle's span " + fmt(t1 - t0) + " s", fmt(ramp));
    } else if (p.has("ramp")) {
      p.at("ramp").fail("no ramp (only the \"smooth-start\" law has one)");
    }
    if (dim == 2)
      return std::make_shared<CirclePath>(Eigen::Vector2d(p.at("centre").vector(2)), p.at("radius").positive(), a0,
                                          p.at("revolutions").number(), t0, t1, law);
    // In space the circle's plane is spanned by two orthonormal vectors u and v.
    const Eigen::Vector3d u = p.at("u").vector(3), v = p.at("v").vector(3);
    constexpr double kOrthonormal = 1e-9;
    if (std::abs(u.norm() - 1.0) > kOrthonormal) p.at("u").fail("a unit vector", "|u| = " + fmt(u.norm()));
    if (std::abs(v.norm() - 1.0) > kOrthonormal) p.at("v").fail("a unit vector", "|v| = " + fmt(v.norm()));
    if (std::abs(u.dot(v)) > kOrthonormal) p.at("v").fail("a vector orthogonal to u", "u . v = " + fmt(u.dot(v)));
    return std::make_shared<CirclePath>(Eigen::Vector3d(p.at("centre").vector(3)), u, v, p.at("radius").positive(), a0,
                                        p.at("revolutions").number(), t0, t1, law, ramp);
  }
  type_field.fail("\"piecewise-polynomial\", \"line\" or \"circle\"");
}

// The path must stay where the arm can reach: within [r_min, r_max] of the base, over [0, duration].
// The extremes of |X| are found exactly (Path::distance_range), so no excursion between samples
// goes unseen.
void check_reach(const JsonField& field, const PlanarChain& c, const Path& path, double duration) {
  double total = 0.0, longest = 0.0;
  for (const Link& l : c.links) {
    total += l.length;
    longest = std::max(longest, l.length);
  }
  const double r_min = std::max(0.0, 2.0 * longest - total);
  const std::string expected = "a path within the arm's reach, " + fmt(r_min) + " <= |X| <= " + fmt(total);
  const Path::DistanceRange r = path.distance_range(0.0, duration);
  if (!(r.greatest <= total + 1e-12)) field.fail(expected, "|X| = " + fmt(r.greatest) + " at t = " + fmt(r.t_greatest));
  if (!(r.least >= r_min - 1e-12)) field.fail(expected, "|X| = " + fmt(r.least) + " at t = " + fmt(r.t_least));
}

}  // namespace

std::string sha256_hex(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr);
  static const char* hex = "0123456789abcdef";
  std::string r;
  for (unsigned int i = 0; i < len; ++i) {
    r += hex[md[i] >> 4];
    r += hex[md[i] & 15];
  }
  return r;
}

Problem parse_problem(const nlohmann::json& content, const std::string& file) {
  const JsonField root(content, file);
  root.only_keys({"name", "description", "robot", "task", "path", "orientation", "initial", "duration", "dt"});
  Problem pb;
  pb.source = file;
  pb.content = content;
  pb.sha256 = sha256_hex(content.dump());
  pb.name = root.at("name").string();
  if (pb.name.empty()) root.at("name").fail("a non-empty name", "an empty string");
  if (const auto d = root.find("description")) pb.description = d->string();
  pb.robot = parse_robot(root.at("robot"), file);
  pb.task = parse_task(root, pb.robot);
  const int n = pb.robot.dof();
  if (n <= pb.task_dim())
    root.at("robot").fail("a redundant arm: more joints than the task's " + std::to_string(pb.task_dim()) + " rows",
                          std::to_string(n) + " joints");

  pb.duration = root.at("duration").positive();
  pb.dt = root.at("dt").positive();
  if (pb.dt > pb.duration) root.at("dt").fail("a step no longer than the duration " + fmt(pb.duration), fmt(pb.dt));
  if (const double nodes = pb.duration / pb.dt; !(nodes <= kMaxNodes))
    root.at("dt").fail("a step giving at most " + fmt(kMaxNodes) + " nodes (duration / dt), dt >= " +
                           fmt(pb.duration / kMaxNodes) + " s for the duration " + fmt(pb.duration) + " s",
                       fmt(pb.dt) + " (" + fmt(nodes) + " nodes)");

  const JsonField path_field = root.at("path");
  pb.path = parse_path(path_field, pb.duration, pb.robot.point_dim());
  if (std::abs(pb.path->start_time()) > kTimeTolerance)
    path_field.fail("a path starting at t = 0", "a start at t = " + fmt(pb.path->start_time()));
  if (pb.path->end_time() < pb.duration - kTimeTolerance)
    path_field.fail("a path covering the duration " + fmt(pb.duration), "an end at t = " + fmt(pb.path->end_time()));
  if (pb.task == TaskKind::pose)
    pb.path = std::make_shared<PosePath>(pb.path, parse_orientation(root.at("orientation"), pb.duration));
  else if (root.has("orientation"))
    root.at("orientation").fail("no orientation (only a \"pose\" task has one)");

  const JsonField init = root.at("initial");
  init.only_keys({"q", "q_deg", "qd"});
  if (init.has("q") == init.has("q_deg"))
    init.fail("exactly one of q (rad) and q_deg", init.has("q") ? "both" : "neither");
  pb.q0 = init.has("q") ? init.at("q").vector(n) : init.at("q_deg").vector(n) * (std::numbers::pi / 180.0);
  pb.qd0 = init.has("qd") ? init.at("qd").vector(n) : VectorXd::Zero(n);

  if (const PlanarChain* c = pb.robot.planar()) check_reach(path_field, *c, *pb.path, pb.duration);

  // The start state must lie on the path: f(q0) = X_des(0), J q_dot0 = X_dot_des(0).
  RobotWorkspace ws(pb.robot);
  MatrixXd J;
  PointVector x0;
  Eigen::Matrix3d R0;
  tip_point(pb.robot, pb.q0, ws, x0, &R0, &J);
  const PathPoint p0 = pb.path->eval(0.0);
  if ((x0 - p0.x).norm() > kStartTolerance)
    init.at(init.has("q") ? "q" : "q_deg")
        .fail("a configuration with f(q0) = X_des(0) = " + fmt(p0.x) + " (to 1e-6 m)", "f(q0) = " + fmt(x0));
  const VectorXd v0 = J * pb.qd0;
  if ((v0 - p0.xd).norm() > kStartTolerance)
    (init.has("qd") ? init.at("qd") : init)
        .fail("joint rates with J qd0 = X_dot_des(0) = " + fmt(p0.xd) + " (to 1e-6 m/s)", "J qd0 = " + fmt(v0));
  if (pb.task == TaskKind::pose) {  // and R(q0) = R_des(0), J_ang qd0 = w_des(0)
    const double angle = rotation_angle_between(p0.R, R0);
    if (angle > kStartTolerance)
      init.at(init.has("q") ? "q" : "q_deg")
          .fail("a configuration with the tip's orientation R(q0) = R_des(0) (to 1e-6 rad)",
                "an orientation " + fmt(angle) + " rad away");
    Matrix6Xd J6(6, n);
    spatial_jacobian(*pb.robot.spatial(), pb.q0, *ws.spatial, J6);
    const Eigen::Vector3d w0 = J6.bottomRows(3) * pb.qd0;
    if ((w0 - p0.w).norm() > kStartTolerance)
      (init.has("qd") ? init.at("qd") : init)
          .fail("joint rates with J_ang qd0 = w_des(0) = " + fmt(Eigen::VectorXd(p0.w)) + " (to 1e-6 rad/s)",
                "J_ang qd0 = " + fmt(Eigen::VectorXd(w0)));
  }
  return pb;
}

Problem read_problem_file(const std::string& file) { return parse_problem(read_json_file(file), file); }

std::string catalogue_dir() {
  if (const char* d = std::getenv("RRB_CATALOGUE_DIR"); d && *d) return d;
  std::error_code ec;
  if (!std::filesystem::is_directory(RRB_DEFAULT_CATALOGUE_DIR, ec) &&
      std::filesystem::is_directory(RRB_INSTALLED_CATALOGUE_DIR, ec))
    return RRB_INSTALLED_CATALOGUE_DIR;
  return RRB_DEFAULT_CATALOGUE_DIR;
}

std::vector<std::string> catalogue_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(catalogue_dir(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Problem load_catalogue_problem(const std::string& name) {
  const auto names = catalogue_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("catalogue " + catalogue_dir(), "", "a problem name (one of " + list + ")", "\"" + name + "\"");
  }
  return read_problem_file((std::filesystem::path(catalogue_dir()) / (name + ".json")).string());
}

}  // namespace rrb
