#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace rrb {
namespace {

constexpr double kReach = 2.0;                                  // m, total length of the arm
constexpr double kMass = 10.0;                                  // kg, total mass
constexpr double kLengthTaper = 0.5;                            // last link length / first
constexpr double kMassTaper = 1.0 / 6;                          // last link mass / first
constexpr double kFirstAngleDeg = 80.0, kLastAngleDeg = -60.0;  // absolute angles of the start curl
constexpr double kLimitFactor = 1.5;                            // torque limit / static torque at the start
constexpr double kRadius = 0.2;                                 // m, of the circle
constexpr double kDuration = 3.0, kDt = 0.001;                  // s
constexpr double kGravity = 9.81;                               // m/s^2, along -y

// v rounded to 3 significant digits.
double round3(double v) {
  if (v == 0.0) return 0.0;
  const double scale = std::pow(10.0, 2.0 - std::floor(std::log10(std::abs(v))));
  return std::round(v * scale) / scale;
}

// x_i = first * taper^(i / (n-1)), scaled so that the x_i sum to total.
std::vector<double> tapered(int n, double taper, double total) {
  std::vector<double> x(static_cast<std::size_t>(n));
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += x[static_cast<std::size_t>(i)] = std::pow(taper, double(i) / (n - 1));
  for (double& v : x) v *= total / sum;
  return x;
}

}  // namespace

nlohmann::json generate_chain_json(int n) {
  if (n < kGeneratedChainMinLinks || n > kGeneratedChainMaxLinks)
    throw std::invalid_argument("generate_chain: n = " + std::to_string(n) + " links; expected " +
                                std::to_string(kGeneratedChainMinLinks) + " to " +
                                std::to_string(kGeneratedChainMaxLinks));
  const std::string name = "chain-" + std::to_string(n) + "-gen";
  const std::vector<double> length = tapered(n, kLengthTaper, kReach), mass = tapered(n, kMassTaper, kMass);

  PlanarChain chain;
  chain.gravity = Vector2d(0.0, -kGravity);
  nlohmann::json links = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Link l;
    l.mass = mass[k];
    l.length = length[k];
    l.com = 0.5 * l.length;  // uniform rod
    l.inertia = l.mass * l.length * l.length / 12.0;
    chain.links.push_back(l);
    links.push_back({{"mass", l.mass}, {"length", l.length}, {"com", l.com}, {"inertia", l.inertia}});
  }

  // The start curl: absolute angles evenly from kFirstAngleDeg to kLastAngleDeg.
  const double deg = std::numbers::pi / 180.0;
  VectorXd q0(n);
  q0[0] = kFirstAngleDeg * deg;
  for (int i = 1; i < n; ++i) q0[i] = (kLastAngleDeg - kFirstAngleDeg) / (n - 1) * deg;

  // Static torques at the start: h(q0, 0), gravity only.
  ChainWorkspace ws(chain);
  VectorXd g(n);
  bias_forces(chain, q0, VectorXd::Zero(n), ws, g);
  std::vector<double> tau_max(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    if (!(std::abs(g[i]) > 0.0)) throw std::logic_error("generate_chain: a zero static torque at the start");
    tau_max[static_cast<std::size_t>(i)] = round3(kLimitFactor * std::abs(g[i]));
  }

  // The circle: through X0 = f(q0), centre kRadius from X0 towards the base.
  const Vector2d x0 = end_effector(chain, q0, ws);
  const Vector2d u = x0.normalized();
  const Vector2d centre = x0 - kRadius * u;
  const double start_angle = std::atan2(u.y(), u.x());

  nlohmann::json j;
  j["name"] = name;
  const std::string links_text = std::to_string(n);
  j["description"] =
      "Generated " + links_text +
      "-link chain in a vertical plane (gravity -9.81 m/s^2 along y): one 2 m, "
      "10 kg arm cut into " +
      links_text +
      " uniform rods tapering geometrically (last link half the first's "
      "length, a sixth of its mass). Start at rest, curled with the links' absolute angles evenly from 80 to "
      "-60 deg; torque limits 1.5 times the static gravity torque there (3 significant digits). One revolution "
      "of a 0.2 m circle through the start point, centred towards the base, quintic time law over 3 s.";
  j["robot"] = {{"type", "planar-chain"},
                {"gravity", {chain.gravity.x(), chain.gravity.y()}},
                {"links", links},
                {"tau_max", tau_max}};
  j["path"] = {{"type", "circle"},  {"centre", {centre.x(), centre.y()}},
               {"radius", kRadius}, {"start_angle", start_angle},
               {"revolutions", 1},  {"law", "quintic"}};
  j["initial"] = {{"q", std::vector<double>(q0.data(), q0.data() + n)}, {"qd", std::vector<double>(n, 0.0)}};
  j["duration"] = kDuration;
  j["dt"] = kDt;
  return j;
}

Problem generate_chain(int n) {
  const nlohmann::json j = generate_chain_json(n);
  return parse_problem(j, "generated:" + j["name"].get<std::string>());
}

}  // namespace rrb
