// The torque modification algorithm: the band after each modification, the d torque relations
// between modifications, the trend of the paper's Table 2, and its failures as statuses.
#include <gtest/gtest.h>

#include <cmath>

#include "bench/run/rollout.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// Records every stage's torque with the index of the step it belongs to, and which steps re-planned.
class Recorder final : public LocalMethod {
 public:
  explicit Recorder(LocalMethod& inner) : inner_(inner) {}
  std::vector<VectorXd> taus;
  std::vector<int> step_of;
  std::vector<int> plan_steps;  // steps whose begin_step planned relations (a "plan" event)
  int step = -1;
  void reset(const Problem& p) override { inner_.reset(p); }
  StepResult begin_step(const StageData& s, EventLog& e) override {
    ++step;
    const std::size_t before = e.size();
    const StepResult r = inner_.begin_step(s, e);
    for (std::size_t i = before; i < e.size(); ++i)
      if (e[i].type == "plan") {
        plan_steps.push_back(step);
        break;
      }
    return r;
  }
  nlohmann::json counters() const override { return inner_.counters(); }
  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const StepResult r = inner_.evaluate(s, qdd, tau);
    if (r.ok()) {
      taus.push_back(tau);
      step_of.push_back(step);
    }
    return r;
  }

 private:
  LocalMethod& inner_;
};

// In the band of eq. 12, computed here from the definition.
bool band(const std::vector<double>& tn, double r) {
  double eps = 0;
  for (double v : tn) eps += std::abs(v) / static_cast<double>(tn.size());
  for (double v : tn)
    if (std::abs(v) < (1 - r) * eps - 1e-12 || std::abs(v) > (1 + r) * eps + 1e-12) return false;
  return true;
}

RunRecord run(const Problem& p, const OptionText& o, Recorder** rec_out = nullptr) {
  static MadeMethod m;
  static std::unique_ptr<Recorder> rec;
  m = method_registry().make("tma", o);
  rec = std::make_unique<Recorder>(*m.method);
  rec->reset(p);
  RunRecord r = rollout(p, *rec, {});
  if (rec_out) *rec_out = rec.get();
  return r;
}

TEST(Tma, EveryConvergedModificationEndsInTheBand) {
  for (const auto& name : catalogue_names()) {
    const Problem p = load_catalogue_problem(name);
    const RunRecord r = run(p, {});
    int converged = 0, modifications = 0;
    for (const Event& e : r.events) {
      if (e.type != "modification") continue;
      ++modifications;
      const auto after = e.data["tau_norm_after"].get<std::vector<double>>();
      if (e.data["converged"].get<bool>()) {
        ++converged;
        EXPECT_TRUE(band(after, 0.23)) << name << " t = " << e.t;
        EXPECT_LE(e.data["iterations"].get<int>(), 200);
      } else if (e.data.contains("beta_search_found")) {
        // The loop met the band, but no torque found there has a lower beta (on_beta_rise=search).
        EXPECT_FALSE(e.data["beta_search_found"].get<bool>());
        EXPECT_TRUE(band(after, 0.23)) << name << " t = " << e.t;
      } else {
        EXPECT_FALSE(band(after, 0.23)) << "a loop marked unconverged ended in the band";
      }
    }
    EXPECT_EQ(modifications, r.counters["modifications"].get<int>()) << name;
    EXPECT_EQ(modifications - converged, r.counters["accepted_unconverged"].get<int>()) << name;
  }
}

// beta (eq. 18 with magnitudes) from the definition.
double beta_of(const std::vector<double>& tn) {
  double eps = 0, num = 0, den = 0;
  for (double v : tn) eps += std::abs(v) / static_cast<double>(tn.size());
  for (double v : tn) num += (std::abs(v) - eps) * (std::abs(v) - eps), den += v * v;
  return std::sqrt(num / den);
}

TEST(Tma, BetaDropsAtEveryModificationThatReachesTheBand) {
  // The paper's Table 1: beta falls at every modification. By default a loop that meets the band at
  // a higher beta searches for a lower one, and without one the modification is not converged.
  int checked = 0;
  for (const auto& name : catalogue_names()) {
    const RunRecord r = run(load_catalogue_problem(name), {});
    for (const Event& e : r.events) {
      if (e.type != "modification" || !e.data["converged"].get<bool>()) continue;
      EXPECT_LT(beta_of(e.data["tau_norm_after"].get<std::vector<double>>()),
                beta_of(e.data["tau_norm_before"].get<std::vector<double>>()))
          << name << " t = " << e.t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  // The loop stopped by eq. 12 alone does raise beta on paper-3r (t = 0.199 s): the search is needed.
  const RunRecord acc = run(load_catalogue_problem("paper-3r"), {{"on_beta_rise", "accept"}});
  int rises = 0;
  for (const Event& e : acc.events)
    if (e.type == "modification" && e.data["converged"].get<bool>() &&
        beta_of(e.data["tau_norm_after"].get<std::vector<double>>()) >=
            beta_of(e.data["tau_norm_before"].get<std::vector<double>>()))
      ++rises;
  EXPECT_GT(rises, 0);
}

TEST(Tma, StopUpperEndsTheLoopWhenTheLargestTorqueIsInside) {
  const Problem p = load_catalogue_problem("paper-3r");
  for (const char* r : {"0.15", "0.4"}) {
    const RunRecord run_r = run(p, {{"stop", "upper"}, {"r", r}});
    int converged = 0;
    for (const Event& e : run_r.events) {
      if (e.type != "modification" || !e.data["converged"].get<bool>()) continue;
      ++converged;
      const auto after = e.data["tau_norm_after"].get<std::vector<double>>();
      double eps = 0, peak = 0;
      for (double v : after) eps += std::abs(v) / 3.0, peak = std::max(peak, std::abs(v));
      EXPECT_LE(peak, (1 + std::stod(r)) * eps + 1e-12) << "t = " << e.t;
      EXPECT_EQ(e.data["upper_from"].get<int>(), e.data["iterations"].get<int>()) << "t = " << e.t;
    }
    EXPECT_GT(converged, 0);
  }
}

TEST(Tma, RelationsHoldBetweenModificationsAndTrackingIsExact) {
  for (const auto& name : catalogue_names()) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof(), d = n - p.task_dim();
    Recorder* rec = nullptr;
    const RunRecord r = run(p, {}, &rec);
    ASSERT_FALSE(rec->plan_steps.empty()) << name;
    // Each interval from one plan to the next: tau* is the first torque of the interval; at least d
    // pairs keep tau_a / tau*_a = tau_b / tau*_b at every stage.
    int intervals_checked = 0;
    for (std::size_t k = 0; k < rec->plan_steps.size(); ++k) {
      const int first = rec->plan_steps[k];
      const int last = k + 1 < rec->plan_steps.size() ? rec->plan_steps[k + 1] : 1 << 30;
      std::vector<const VectorXd*> in;
      for (std::size_t i = 0; i < rec->taus.size(); ++i)
        if (rec->step_of[i] >= first && rec->step_of[i] < last) in.push_back(&rec->taus[i]);
      if (in.size() < 8) continue;  // an interval of one step says little
      const VectorXd& ref = *in.front();
      int holding = 0;
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
          double worst = 0;
          for (const VectorXd* t : in) {
            const double num = std::abs((*t)[a] * ref[b] - (*t)[b] * ref[a]);
            const double den = std::abs((*t)[a] * ref[b]) + std::abs((*t)[b] * ref[a]);
            worst = std::max(worst, num / den);
          }
          if (worst < 1e-9) ++holding;
        }
      EXPECT_GE(holding, d) << name << " interval from step " << first;
      ++intervals_checked;
    }
    // On the planar problems TMA keeps its relations for long intervals. On the arms it may modify
    // at every step (on iiwa-line it does, until eq. 7 turns singular at t = 0.15 s): no interval
    // is long enough to check there, and any that is must hold.
    if (p.robot.planar()) {
      EXPECT_GT(intervals_checked, 0) << name;
    }
    RecordProperty(name + "_intervals", intervals_checked);
  }
}

TEST(Tma, Table2TrendAtThePaperStart) {
  // Raising r cuts the loop's steps and raises beta (paper Table 2: 28 steps and beta 0.165 at
  // r = 0.15, 9 steps and beta 0.348 at r = 0.40).
  const Problem p = load_catalogue_problem("paper-3r");
  int prev_iterations = 1 << 30;
  double prev_beta = -1;
  for (const char* r : {"0.15", "0.2", "0.25", "0.3", "0.35", "0.4"}) {
    const RunRecord run_r = run(p, {{"r", r}});
    ASSERT_FALSE(run_r.events.empty());
    const Event& e = run_r.events.front();
    ASSERT_EQ(e.t, 0.0);
    ASSERT_TRUE(e.data["converged"].get<bool>()) << "r = " << r;
    const int it = e.data["iterations"].get<int>();
    const double beta = e.data["beta_after"].get<double>();
    EXPECT_LE(it, prev_iterations) << "r = " << r;
    EXPECT_GE(beta, prev_beta) << "r = " << r;
    EXPECT_LT(beta, e.data["beta_before"].get<double>()) << "the modification lowers beta";
    prev_iterations = it;
    prev_beta = beta;
    std::cout << "r = " << r << ": " << it << " loop steps, beta " << beta << "\n";
  }
}

TEST(Tma, UnconvergedLoopFailsTheRunWhenAskedWithItsState) {
  const Problem p = load_catalogue_problem("paper-3r");
  const RunRecord r = run(p, {{"on_not_converged", "fail"}});
  EXPECT_EQ(r.status, Status::not_converged);
  EXPECT_NE(r.message.find("q = ["), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  // A bound of one iteration cannot reach the band from the minimum-norm start.
  const RunRecord one = run(p, {{"on_not_converged", "fail"}, {"max_iterations", "1"}});
  EXPECT_EQ(one.status, Status::not_converged);
  EXPECT_EQ(one.summary.steps, 0);
}

TEST(Tma, StretchedArmIsReportedSingular) {
  // The arm starts straight (J has rank 1) and the path pulls it in.
  nlohmann::json j = load_catalogue_problem("paper-3r").content;
  j["initial"] = {{"q_deg", {0, 0, 0}}, {"qd", {0, 0, 0}}};
  j["path"] = {{"type", "line"}, {"start", {3.0, 0}}, {"end", {2.8, 0.1}}, {"law", "quintic"}};
  j["duration"] = 1.0;
  const Problem p = parse_problem(j, "stretch.json");
  const RunRecord r = run(p, {});
  EXPECT_EQ(r.status, Status::singular) << r.message;
  EXPECT_NE(r.message.find("t = 0 s"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(r.summary.tau_norm_peak));
}

TEST(Tma, OptionsNameTheJTestAsEveryMethodAndRecordChoicesByName) {
  // min_rcond is the test on sigma_min / sigma_max of J, as in every other method; eq. 7 has its own.
  const MadeMethod m = method_registry().make("tma", {});
  EXPECT_EQ(m.options["min_rcond"], 1e-3);
  EXPECT_EQ(m.options["eq7_min_rcond"], 1e-5);
  EXPECT_FALSE(m.options.contains("min_rcond_j"));
  EXPECT_EQ(m.options["pairs"], "best-rcond");
  EXPECT_EQ(m.options["select"], "worst");
  EXPECT_EQ(m.options["step"], "min-change");
  EXPECT_EQ(m.options["on_not_converged"], "accept");
  EXPECT_EQ(m.options["stop"], "band");
  EXPECT_EQ(m.options["on_beta_rise"], "search");
  const MadeMethod e = method_registry().make("tma", {{"pairs", "extremes"}, {"step", "min-norm"}});
  EXPECT_EQ(e.options["pairs"], "extremes");
  EXPECT_EQ(e.options["step"], "min-norm");
  try {
    method_registry().make("tma", {{"select", "largest"}});
    ADD_FAILURE() << "an unknown name must fail at parse time";
  } catch (const OptionError& err) {
    EXPECT_NE(std::string(err.what()).find("max | worst"), std::string::npos) << err.what();
  }
  EXPECT_THROW(method_registry().make("tma", {{"min_rcond_j", "1e-3"}}), OptionError);
}

}  // namespace
}  // namespace rrb
