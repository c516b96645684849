#include "bench/paper/paper_tables.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "bench/paper/line_scan.hpp"
#include "bench/paper/paper_values.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/io/text.hpp"
#include "solvers/method.hpp"

namespace rrb::paper {
namespace {

std::string f(double v, int digits = 3) { return format_fixed(v, digits); }

RunRecord run_tma(const Problem& p, const OptionText& options) {
  return run_local(p, MethodSpec{"tma", "tma", options}, RolloutOptions{});
}

// The problem over its first five steps only: Table 2 reads the first modification (t = 0), and the
// loops after it would cost the runs most of their time (up to 1000 steps each for some readings).
Problem first_steps(const Problem& p) {
  nlohmann::json j = p.content;
  j["duration"] = 5 * p.dt;
  return parse_problem(j, p.name + " (first steps)");
}

const Event* first_modification(const RunRecord& r) {
  for (const Event& e : r.events)
    if (e.type == "modification") return &e;
  return nullptr;
}

std::string options_text(const OptionText& o) {
  std::string s;
  for (const auto& [k, v] : o) s += (s.empty() ? "" : ",") + k + "=" + v;
  return s.empty() ? "defaults" : s;
}

// "yes", "no", or "band, beta rose" (the loop met the band, but only at a higher beta).
std::string outcome(const Event& e) {
  if (e.data["converged"].get<bool>()) return "yes";
  return e.data.contains("beta_search_found") ? "band, beta rose" : "no";
}

}  // namespace

std::string table1_section(const RunRecord& tma) {
  std::ostringstream o;
  o << "## Table 1: eps and beta before and after each TMA modification (r = 0.23)\n\n"
    << "The paper's Table 1 has six modifications, at t = 0, 0.025, 0.055, 0.074, 0.089, 0.104 s, with beta "
       "falling from 0.449 to 0.214 at the start and by about 0.01 at each later one, eps near 0.314 throughout.\n\n"
    << "| t (s) | eps before | beta before | eps after | beta after | loop steps | converged |\n"
    << "|---:|---:|---:|---:|---:|---:|---|\n";
  int rows = 0, unconverged = 0, total = 0, converged = 0, fell = 0, rose = 0;
  double first_unconverged = -1;
  for (const Event& e : tma.events) {
    if (e.type != "modification") continue;
    ++total;
    const bool conv = e.data["converged"].get<bool>();
    if (conv) {
      ++converged;
      if (e.data["beta_after"].get<double>() < e.data["beta_before"].get<double>()) ++fell;
    } else {
      ++unconverged;
      if (e.data.contains("beta_search_found")) ++rose;
      if (first_unconverged < 0) first_unconverged = e.t;
    }
    if (rows < 12 && (conv || unconverged <= 2)) {
      ++rows;
      o << "| " << f(e.t) << " | " << f(e.data["eps_before"].get<double>()) << " | "
        << f(e.data["beta_before"].get<double>(), 5) << " | " << f(e.data["eps_after"].get<double>()) << " | "
        << f(e.data["beta_after"].get<double>(), 5) << " | " << e.data["iterations"].get<int>() << " | " << outcome(e)
        << " |\n";
    }
  }
  o << "\n" << total << " modifications in all, " << unconverged << " of which did not converge";
  if (first_unconverged >= 0) o << " (the first at t = " << f(first_unconverged) << " s)";
  o << "; " << rose << " of those met the band only at a higher beta. Beta fell at " << fell << " of the " << converged
    << " converged modifications. Run status: " << to_string(tma.status)
    << (tma.message.empty() ? "" : " (" + tma.message + ")") << "; peak |tau'| " << f(tma.summary.tau_norm_peak)
    << ", mean beta " << f(tma.summary.beta_mean) << ", max path error " << format_number(tma.summary.path_error_max, 3)
    << " m.\n\n";
  return o.str();
}

std::string beta_section(const Problem& p, const RunRecord& tma, const RunRecord& accepted) {
  std::ostringstream o;
  o << "### Beta at each modification\n\n"
    << "The paper's Table 1 has beta falling at every modification. With the loop stopped by eq. 12 alone "
       "(`tma:on_beta_rise=accept`) a loop can meet the band at a higher beta than it started from. By default "
       "(`on_beta_rise=search`) such a loop looks for a torque meeting the band with a lower beta: the band's "
       "edge on its last step (a shorter step), points between its start and end, and the loop run with the "
       "other select rule; where there is none the modification counts as not converged. Each modification "
       "that met the band at a higher beta under `accept`, with the default run's modification at the same "
       "time, and a dense scan (800001 points, the band's edges by bisection) of the line of all exactly "
       "tracking torques at that state (n = 3, one redundant degree of freedom: any pair, step or select rule "
       "can only move along it): the lowest beta among its torques meeting the band, at any load and within "
       "the limits (max |tau'| <= 1).\n\n"
    << "| t (s) | beta before | after, accept | after, default | default converged | lowest beta in the band | "
       "lowest within the limits |\n|---:|---:|---:|---:|---:|---:|---:|\n";
  int rises = 0, possible = 0;
  for (const Event& e : accepted.events) {
    const double before = e.type == "modification" ? e.data["beta_before"].get<double>() : 0.0;
    if (e.type != "modification" || !e.data["converged"].get<bool>() || e.data["beta_after"].get<double>() < before)
      continue;
    ++rises;
    std::size_t k = 0;
    while (k + 1 < accepted.series.t.size() && accepted.series.t[k] < e.t - 1e-12) ++k;
    const Eigen::Index c = static_cast<Eigen::Index>(k);
    const LineScan s =
        scan_tracking_line(p, accepted.series.t[k], accepted.series.q.col(c), accepted.series.qd.col(c), 0.23);
    if (s.lowest_beta_in_band_within_limits < before) ++possible;
    const Event* d = nullptr;
    for (const Event& x : tma.events)
      if (x.type == "modification" && std::abs(x.t - e.t) < 1e-12) d = &x;
    o << "| " << f(e.t) << " | " << f(before, 5) << " | " << f(e.data["beta_after"].get<double>(), 5) << " | "
      << (d ? f(d->data["beta_after"].get<double>(), 5) : "-") << " | "
      << (d ? (d->data["converged"].get<bool>() ? "yes" : "no") : "-") << " | " << f(s.lowest_beta_in_band, 5) << " | "
      << f(s.lowest_beta_in_band_within_limits, 5) << " |\n";
  }
  int failed = 0;
  for (const Event& e : tma.events)
    if (e.type == "modification" && e.data.contains("beta_search_found") && !e.data["beta_search_found"].get<bool>())
      ++failed;
  o << "\n"
    << rises << " modification(s) raised beta under `accept`; at " << possible << " of them the line holds a torque "
    << "within the limits meeting the band with a lower beta. In the default run " << failed
    << " loop(s) met the band only at a higher beta (counted as not converged).\n\n";
  return o.str();
}

std::vector<Reading> table2_readings() {
  const std::string kfit = format_number(paper_k_fit(), 3);
  // Beyond the default, the loop's bounds are lifted (1000 steps, no stall rule: a small k may take
  // more than 20 steps to get closer to the band at all), so that only the stopping rule differs.
  std::vector<Reading> v = {
      {"band, worst, k = 0.96 (default)", {}, "every torque in the band; the worst torque scaled"},
      {"band, max, k = 0.96", {{"select", "max"}}, "every torque in the band; the largest scaled (eq. 14)"},
      {"upper, k = 0.96", {{"stop", "upper"}}, "stop as soon as the largest torque is inside the band"},
      {"lower, worst, k = 0.96", {{"stop", "lower"}}, "stop as soon as the smallest torque is inside the band"},
      {"upper, k = " + kfit, {{"stop", "upper"}, {"k", kfit}}, "the largest torque inside; k fitted to the paper"},
      {"band, worst, k = " + kfit, {{"k", kfit}}, "every torque in the band; k fitted to the paper"},
  };
  for (std::size_t i = 1; i < v.size(); ++i) {
    v[i].options["max_iterations"] = "1000";
    v[i].options["stall_iterations"] = "1000";
  }
  return v;
}

double paper_k_fit() {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (const Start& s : kTable2) {
    const double x = std::log(1.0 + s.r), y = s.steps;
    sx += x, sy += y, sxx += x * x, sxy += x * y, n += 1;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);  // steps per unit ln(1 + r): -1 / ln(1 / k)
  return std::exp(1.0 / slope);
}

std::string table2_section(const Problem& full) {
  const Problem p = first_steps(full);
  std::ostringstream o;
  o << "## Table 2: band half-width r against loop steps and beta at the start point\n\n"
    << "Each reading of the loop's stopping rule beside the paper's figures. Loop steps and beta are those of "
       "the first modification (t = 0; the runs cover the first five steps). Upper / lower side from: the loop step "
       "from which that side of the band "
       "held to the loop's end (0: at the start; -: not at the end); the later one is the side that kept the "
       "loop going. The paper's steps fall by about one per 0.01 of ln(1 + r), as if the largest torque were "
       "scaled by k = "
    << format_number(paper_k_fit(), 4)
    << " at each step until it reached (1 + r) eps (least squares over the six rows).\n\n";
  struct Score {
    std::string name;
    double steps_rms = 0, beta_rms = 0;
    int fall = 0;
    bool all = true;
  };
  std::vector<Score> scores;
  for (const Reading& reading : table2_readings()) {
    o << "### " << reading.name << "\n\n"
      << reading.meaning << " (`tma:" << options_text(reading.options) << "`).\n\n"
      << "| r | loop steps | upper side from | lower side from | beta after | beta / r | paper steps | paper beta "
         "| paper beta / r |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    Score sc{reading.name};
    int first_steps = -1, last_steps = -1;
    for (const Start& row : kTable2) {
      OptionText opts = reading.options;
      opts["r"] = format_number(row.r);
      const RunRecord r = run_tma(p, opts);
      const Event* e = first_modification(r);
      o << "| " << format_number(row.r) << " | ";
      if (e == nullptr) {
        o << "- | - | - | - | - | ";
        sc.all = false;
      } else {
        const int it = e->data["iterations"].get<int>();
        const double beta = e->data["beta_after"].get<double>();
        const auto side = [&](const char* key) {
          const int v = e->data[key].get<int>();
          return v < 0 ? std::string("-") : std::to_string(v);
        };
        o << it << (e->data["converged"].get<bool>() ? "" : " (not converged)") << " | " << side("upper_from") << " | "
          << side("lower_from") << " | " << f(beta) << " | " << f(beta / row.r, 2) << " | ";
        sc.all = sc.all && e->data["converged"].get<bool>();
        sc.steps_rms += (it - row.steps) * (it - row.steps);
        sc.beta_rms += (beta - row.beta) * (beta - row.beta);
        if (first_steps < 0) first_steps = it;
        last_steps = it;
      }
      o << row.steps << " | " << f(row.beta, 4) << " | " << f(row.beta / row.r, 2) << " |\n";
    }
    const double n = static_cast<double>(std::size(kTable2));
    sc.steps_rms = std::sqrt(sc.steps_rms / n);
    sc.beta_rms = std::sqrt(sc.beta_rms / n);
    sc.fall = first_steps - last_steps;
    scores.push_back(sc);
    o << "\n";
  }
  o << "### The readings against the paper\n\n"
    << "Fall: loop steps at r = 0.15 less those at r = 0.40 (paper: " << kTable2[0].steps - kTable2[5].steps
    << "). RMS differences from the paper's rows.\n\n"
    << "| reading | every loop converged | fall in steps | RMS steps | RMS beta |\n|---|---|---:|---:|---:|\n";
  const Score* by_beta = nullptr;
  const Score* by_fall = nullptr;
  const int paper_fall = kTable2[0].steps - kTable2[std::size(kTable2) - 1].steps;
  for (const Score& s : scores) {
    o << "| " << s.name << " | " << (s.all ? "yes" : "no") << " | " << s.fall << " | " << f(s.steps_rms, 1) << " | "
      << f(s.beta_rms) << " |\n";
    if (!s.all) continue;
    if (!by_beta || s.beta_rms < by_beta->beta_rms) by_beta = &s;
    if (!by_fall || std::abs(s.fall - paper_fall) < std::abs(by_fall->fall - paper_fall)) by_fall = &s;
  }
  o << "\nA loop that did not converge counts with its steps (the bound). Among the readings whose loops all "
       "converged, closest to the paper's beta: "
    << (by_beta ? by_beta->name : "none") << "; closest to its fall in steps: " << (by_fall ? by_fall->name : "none")
    << ".\n\n";
  return o.str();
}

}  // namespace rrb::paper
