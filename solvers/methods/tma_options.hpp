// tma's options (solvers/methods/tma.cpp; docs/methods.md, "Algorithm 2"): their defaults, names
// and descriptions, as `rrbench list` prints them.
#pragma once

#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

// Included by tma.cpp alone: internal linkage, as the options had inside it.
namespace rrb::tma {
namespace {

// The enum-like options, each with its name table (the names users type and results record).
enum class PairRule { best_rcond, consecutive, extremes };
enum class SelectRule { max, worst };
enum class StepRule { min_change, min_norm };
enum class OnNotConverged { accept, fail };
enum class StopRule { band, upper, lower };
enum class OnBetaRise { search, accept };
const ChoiceTable<PairRule> kPairRules{
    {"best-rcond", PairRule::best_rcond}, {"consecutive", PairRule::consecutive}, {"extremes", PairRule::extremes}};
const ChoiceTable<SelectRule> kSelectRules{{"max", SelectRule::max}, {"worst", SelectRule::worst}};
const ChoiceTable<StepRule> kStepRules{{"min-change", StepRule::min_change}, {"min-norm", StepRule::min_norm}};
const ChoiceTable<OnNotConverged> kOnNotConverged{{"accept", OnNotConverged::accept}, {"fail", OnNotConverged::fail}};
const ChoiceTable<StopRule> kStopRules{
    {"band", StopRule::band}, {"upper", StopRule::upper}, {"lower", StopRule::lower}};
const ChoiceTable<OnBetaRise> kOnBetaRise{{"search", OnBetaRise::search}, {"accept", OnBetaRise::accept}};

struct TmaOptions {
  double r = 0.23;  // band half-width (clearance index) of eq. 12; the paper's value
  // Reduction factor per loop iteration (the paper gives none); chosen against the paper's Table 2
  // (docs/methods.md, "The modification loop").
  double k = 0.96;
  int max_iterations = 200;   // bound of the modification loop (the paper's largest count is 28)
  int stall_iterations = 20;  // the loop also stops when this many iterations bring it no closer to the band
  double eps_min = 1e-6;      // below this mean load there is nothing to distribute: minimum-norm, no plan
  PairRule pairs = PairRule::best_rcond;  // rule choosing the d torque pairs of eq. 13 (docs/methods.md)
  double replan_rcond = 1e-3;             // in the band but eq. 7 this ill-conditioned: re-plan the relations from here
  // Which torque the loop modifies: max (the paper's eq. 14: the largest, scaled by k) or worst (the
  // torque farthest outside the band: scaled by k above it, by 1/k below it; but the largest by k
  // whenever the peak has grown past the loop's start, since the band is scale-free and raising
  // torques could otherwise climb to huge, evenly shared loads). Measured: docs/methods.md.
  SelectRule select = SelectRule::worst;
  StepRule step = StepRule::min_change;  // eq. 17 for d > 1: min-norm solution, or min-norm change from the iterate
  // accept: keep the loop's best iterate, counted; fail: status not_converged
  OnNotConverged on_not_converged = OnNotConverged::accept;
  // Which reading of eq. 12 ends the loop and, between modifications, counts as leaving the band:
  // band (both sides, as printed), upper (the largest |tau'| <= (1 + r) eps), lower (the smallest
  // >= (1 - r) eps). Measured against the paper's Table 2: docs/methods.md.
  StopRule stop = StopRule::band;
  // A loop that met the band with a beta above its start's: search (shorter steps, the other select
  // rule) for a torque in the band with a lower beta, else count the modification unconverged; or
  // accept it as eq. 12 alone would.
  OnBetaRise on_beta_rise = OnBetaRise::search;
  double min_rcond = 1e-3;      // J is singular when sigma_min / sigma_max falls below this (as hs-pinv)
  double eq7_min_rcond = 1e-5;  // eq. 7 (row-equilibrated) is singular below this reciprocal condition estimate
  // Null-space damping k (1/s): -k (I - J_M^+ J) q_dot added to TMA's acceleration, which is eq. 7 with
  // alpha = L tau_d, tau_d = -k M (I - J_M^+ J) q_dot (docs/methods.md): the relations, the band and the
  // modification loop are about the torque less tau_d. 0 = the paper's algorithm.
  double damping = 0.0;

  static void declare(OptionBinder<TmaOptions>& b) {
    b.real("r", &TmaOptions::r, "band half-width: (1-r) eps <= |tau'_i| <= (1+r) eps (eq. 12)", Range::open(0.0, 1.0));
    b.real("k", &TmaOptions::k, "factor applied to the largest torque in each loop iteration (eq. 15)",
           Range::open(0.0, 1.0));
    b.integer("max_iterations", &TmaOptions::max_iterations, "bound of the modification loop", 1, 1000000);
    b.integer("stall_iterations", &TmaOptions::stall_iterations,
              "the loop gives up after this many iterations without getting closer to the band", 1, 1000000);
    b.real("eps_min", &TmaOptions::eps_min,
           "mean normalised load below which no relation is planned (the arm at rest): minimum-norm solution",
           Range::at_least(0.0));
    b.choice("pairs", &TmaOptions::pairs,
             "torque pairs of eq. 13: consecutive joints (i, i+1); extremes (largest with smallest |tau'*|); "
             "best-rcond (of all pairs when d = 1, else of those two sets, the one whose eq. 7 is best conditioned)",
             kPairRules);
    b.real("replan_rcond", &TmaOptions::replan_rcond,
           "re-plan the relations (without a modification) when eq. 7's reciprocal condition falls below this",
           Range::open(0.0, 1.0));
    b.choice("select", &TmaOptions::select,
             "torque modified in each loop iteration: max = the largest |tau'| scaled by k (the paper's "
             "example, eq. 14); worst = the torque farthest outside the band, scaled by k if above it, 1/k if below "
             "(the largest by k while the peak exceeds the loop's starting peak)",
             kSelectRules);
    b.choice("step", &TmaOptions::step,
             "eq. 15 has d - 1 free directions: min-norm takes its minimum-norm solution (eq. 17 as printed), "
             "min-change the minimum-norm change from the current iterate (the same when d = 1)",
             kStepRules);
    b.choice("on_not_converged", &TmaOptions::on_not_converged,
             "a loop that hits its bound: accept its iterate closest to the band and count it (in the counters and "
             "the event), or fail the run with status not_converged",
             kOnNotConverged);
    b.choice("stop", &TmaOptions::stop,
             "reading of eq. 12 that ends the loop and triggers the next modification: band = every torque in "
             "the band; upper = the largest |tau'| <= (1+r) eps; lower = the smallest |tau'| >= (1-r) eps",
             kStopRules);
    b.choice("on_beta_rise", &TmaOptions::on_beta_rise,
             "a loop that meets the band with a higher beta than its start: search = look along its last step, "
             "its whole path and the loop with the other select rule for a torque meeting the band with a lower "
             "beta, else count the modification unconverged; accept = stop at eq. 12 regardless of beta",
             kOnBetaRise);
    b.real("min_rcond", &TmaOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this (a kinematic singularity)",
           Range::open(0.0, 1.0));
    b.real("eq7_min_rcond", &TmaOptions::eq7_min_rcond,
           "reciprocal condition estimate of the row-equilibrated eq. 7 below which it is singular",
           Range::open(0.0, 1.0));
    declare_damping(b, &TmaOptions::damping);
  }
};

}  // namespace
}  // namespace rrb::tma
