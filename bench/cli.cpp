// rrbench: the command line of the suite. Exit status 0 on success, 2 on bad input (one message
// naming the file and field), 1 on any other failure, 130 when interrupted.
#include "bench/cli.hpp"

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "bench/paper_note.hpp"
#include "bench/results.hpp"
#include "bench/runner.hpp"
#include "bench/start_optimiser.hpp"
#include "problems/json_input.hpp"
#include "solvers/method.hpp"

namespace {

using namespace rrb;

// Set by SIGINT/SIGTERM: the run in flight is abandoned, every finished run is already on disk.
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }

int cmd_list() {
  std::cout << "Problems (" << catalogue_dir() << "):\n";
  for (const auto& name : catalogue_names()) {
    std::string line = "  " + name;
    try {
      const Problem p = load_catalogue_problem(name);
      line += "  (" + std::to_string(p.robot.dof()) + " joints, " + format_number(p.duration) +
              " s, dt " + format_number(p.dt) + " s)";
    } catch (const InputError& e) {
      line += "  [invalid: " + std::string(e.what()) + "]";
    }
    std::cout << line << "\n";
  }
  std::cout << "\nMethods:\n";
  for (const auto& m : method_registry().list()) {
    std::cout << "  " << m.name << (m.kind == MethodKind::whole_path ? "  [whole path]" : "")
              << (m.exact_tracking ? "" : "  [approximate tracking]") << "\n    "
              << m.summary << "\n";
    for (const auto& o : m.options)
      std::cout << "    " << o.name << " = " << o.default_value << "  (" << o.type << ", " << o.accepted
                << ")  " << o.doc << "\n";
  }
  return 0;
}

struct RunArgs {
  std::vector<std::string> problems, problem_files, solvers;
  std::string out;
  bool series = false;
  int repeat = 1;
  double time_limit = 0.0;
  bool optimise_start = false;
  StartSearch start;
};

int cmd_run(const RunArgs& a) {
  // Everything is read and validated before the first run, so bad input never half-writes.
  std::vector<Problem> problems;
  for (const auto& n : a.problems) problems.push_back(load_catalogue_problem(n));
  for (const auto& f : a.problem_files) problems.push_back(load_problem_file(f));
  if (problems.empty()) problems.push_back(load_catalogue_problem("paper-3r"));
  std::vector<nlohmann::json> start_info(problems.size());
  if (a.optimise_start)
    for (std::size_t i = 0; i < problems.size(); ++i) {
      std::cerr << "optimising the start of " << problems[i].name << " (" << a.start.objective << ", "
                << a.start.method << ") ..." << std::flush;
      StartResult sr = optimise_start(problems[i], a.start);
      std::cerr << " " << sr.info["value_given"].get<double>() << " -> " << sr.info["value_chosen"].get<double>()
                << "\n";
      problems[i] = std::move(sr.problem);
      start_info[i] = std::move(sr.info);
    }
  std::vector<MethodSpec> specs;
  for (const auto& s : a.solvers) {
    try {
      specs.push_back(parse_method_spec(s));
    } catch (const OptionError& e) {
      throw InputError("command line", "-s " + s, e.expected() + " for option " + e.option(), e.found());
    } catch (const std::out_of_range& e) {
      throw InputError("command line", "-s " + s, "a registered method (rrbench list)", e.what());
    }
  }
  if (specs.empty())
    for (const auto& m : method_registry().list()) specs.push_back(parse_method_spec(m.name));
  if (!a.out.empty()) {
    const std::filesystem::path dir = std::filesystem::path(a.out).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw InputError("command line", "--out " + a.out, "a file in an existing folder", "no folder " + dir.string());
  }

  RolloutOptions ro;
  ro.record_series = a.series;
  ro.time_limit_s = a.time_limit;
  ro.stop = &g_interrupted;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  nlohmann::json runs = nlohmann::json::array();
  const std::size_t total = problems.size() * specs.size();
  for (std::size_t pi = 0; pi < problems.size(); ++pi)
    for (const auto& spec : specs) {
      const Problem& p = problems[pi];
      if (g_interrupted) break;
      std::cerr << "[" << runs.size() + 1 << "/" << total << "] " << p.name << " / " << spec.label << " ..."
                << std::flush;
      nlohmann::json run = execute_run(p, spec, ro, a.repeat);
      if (!start_info[pi].is_null()) run["start_optimisation"] = start_info[pi];
      if (g_interrupted) break;  // the run in flight was cut short: not a result
      runs.push_back(std::move(run));
      std::cerr << " " << runs.back()["status"].get<std::string>() << "\n";
      // Written after every run, atomically: an interruption loses at most the run in flight.
      if (!a.out.empty()) write_file_atomically(a.out, results_document(runs).dump(1) + "\n");
    }
  std::cout << markdown_table(runs);
  if (g_interrupted) {
    std::cerr << "\ninterrupted: " << runs.size() << " of " << total << " runs finished"
              << (a.out.empty() ? "" : " and written to " + a.out) << "\n";
    return 130;
  }
  if (!a.out.empty()) std::cerr << "wrote " << a.out << "\n";
  return 0;
}

}  // namespace

int rrb::rrbench_main(int argc, char** argv) {
  CLI::App app{"rrbench: redundancy resolution of redundant planar arms under load-distribution goals"};
  app.require_subcommand(1);
  app.set_version_flag("--version", RRB_VERSION);

  auto* list = app.add_subcommand("list", "List catalogue problems and registered methods with their options");

  RunArgs ra;
  auto* run = app.add_subcommand("run", "Run methods on problems; print the comparison table");
  run->add_option("-p,--problem", ra.problems, "Catalogue problem name (repeatable; default paper-3r)");
  run->add_option("--problem-file", ra.problem_files, "Problem JSON file (repeatable)");
  run->add_option("-s,--solver", ra.solvers,
                  "Method with options, NAME[:k=v,...] (repeatable; default every registered method)");
  run->add_option("--out", ra.out, "Write the results JSON here (atomically)");
  run->add_flag("--series", ra.series, "Record per-node series in the JSON");
  run->add_option("--repeat", ra.repeat, "Run each cell N times and pool the timings")->check(CLI::Range(1, 1000));
  run->add_option("--time-limit", ra.time_limit, "Wall-clock limit of each run in seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--optimise-start", ra.optimise_start,
                "Search the start configuration's self-motion (NLopt, global) before running");
  run->add_option("--start-objective", ra.start.objective, "beta0 (default) or peak")
      ->check(CLI::IsMember({"beta0", "peak"}));
  run->add_option("--start-method", ra.start.method, "Method measured by the start objective (default hs-pinv)");
  run->add_option("--start-algorithm", ra.start.algorithm, "NLopt global algorithm (default GN_DIRECT_L)");
  run->add_option("--start-evaluations", ra.start.max_evaluations, "Objective evaluations of the search")
      ->check(CLI::Range(1, 1000000));

  std::string note_out;
  auto* note = app.add_subcommand("paper-note", "Write the paper comparison note (results/paper-3r.md)");
  note->add_option("--out", note_out, "Markdown file to write (atomically); stdout when absent");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    if (list->parsed()) return cmd_list();
    if (run->parsed()) return cmd_run(ra);
    if (note->parsed()) {
      const std::string text = paper_note();
      if (note_out.empty()) std::cout << text;
      else write_file_atomically(note_out, text);
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "rrbench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rrbench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
