// rrbench: the command line of the suite. Exit status 0 on success, 2 on bad input (one message
// naming the file and field), 1 on any other failure, 130 when interrupted.
#include "bench/cli.hpp"
#include "problems/io/problem_file.hpp"

#include <unistd.h>
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "bench/paper/paper_note.hpp"
#include "bench/record/atomic_file.hpp"
#include "bench/record/csv.hpp"
#include "bench/record/results_io.hpp"
#include "bench/record/table.hpp"
#include "bench/report/report.hpp"
#include "bench/run/child_run.hpp"
#include "bench/run/runner.hpp"
#include "bench/run/start_optimiser.hpp"
#include "bench/suite/suite_run.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/json_input.hpp"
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
      line += std::string("  (") + (p.robot.planar() ? "planar chain" : "spatial arm") + ", " +
              std::to_string(p.robot.dof()) + " joints, task of " + std::to_string(p.task_dim()) + " rows, " +
              format_number(p.duration) + " s, dt " + format_number(p.dt) + " s)";
    } catch (const InputError& e) {
      line += "  [invalid: " + std::string(e.what()) + "]";
    }
    std::cout << line << "\n";
  }
  std::cout << "\nSuites (" << suite_dir() << "):\n";
  for (const auto& name : suite_names()) std::cout << "  " << name << "\n";
  std::cout << "\nMethods:\n";
  for (const auto& m : method_registry().list()) {
    std::cout << "  " << m.name << (m.kind == MethodKind::whole_path ? "  [whole path]" : "")
              << (m.exact_tracking ? "" : "  [approximate tracking]") << "\n    " << m.summary << "\n";
    for (const auto& o : m.options)
      std::cout << "    " << o.name << " = " << o.default_value << "  (" << o.type << ", " << o.accepted << ")  "
                << o.doc << "\n";
  }
  return 0;
}

struct RunArgs {
  std::vector<std::string> problems, problem_files, methods;
  std::string out;
  bool series = false;
  int repeat = 1;
  double time_limit = 0.0;
  bool optimise_start = false;
  StartSearch start;
};

int cmd_run(const RunArgs& a) {
  // Everything is read and validated before the first run, so bad input never half-writes.
  if (a.optimise_start) check_start_search(a.start);
  std::vector<Problem> problems;
  for (const auto& n : a.problems) problems.push_back(load_catalogue_problem(n));
  for (const auto& f : a.problem_files) problems.push_back(read_problem_file(f));
  if (problems.empty()) problems.push_back(load_catalogue_problem("paper-3r"));
  std::vector<nlohmann::json> start_info(problems.size());  // the search's record, per problem
  if (a.optimise_start)
    for (std::size_t i = 0; i < problems.size(); ++i) {
      std::cerr << "optimising the start of " << problems[i].name << " (" << a.start.objective << ", " << a.start.method
                << ") ..." << std::flush;
      StartResult sr = optimise_start(problems[i], a.start);
      std::cerr << " " << sr.info["value_given"].get<double>() << " -> " << sr.info["value_chosen"].get<double>()
                << "\n";
      problems[i] = std::move(sr.problem);
      start_info[i] = std::move(sr.info);
    }
  std::vector<MethodSpec> specs;
  for (const auto& s : a.methods) specs.push_back(parse_method_spec(s, "command line", "-m " + s));
  if (specs.empty())
    for (const auto& m : method_registry().list()) specs.push_back(parse_method_spec(m.name, "registry", m.name));
  if (!a.out.empty()) {
    check_output_folder("--out", a.out);
    check_not_an_input("--out", a.out, a.problem_files);
  }
  OutputLock lock("--out", a.out);

  RolloutOptions ro;
  ro.record_series = a.series;
  ro.time_limit_s = a.time_limit;
  ro.stop = &g_interrupted;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::vector<RunRecord> runs;
  const std::size_t total = problems.size() * specs.size();
  std::mutex writing;  // held while runs or the results file change, so the watchdog never cuts a write
  const auto say_interrupted = [&] {
    std::cout << markdown_table(runs) << std::flush;
    std::cerr << "\ninterrupted: " << runs.size() << " of " << total << " runs finished"
              << (a.out.empty() || runs.empty() ? "" : " and written to " + a.out) << "\n";
  };
  // The interrupt's backstop: a run in flight that has not stopped a second after the signal (a
  // method without a stop check, or a solver inside one long call, such as MUMPS analysing a large
  // whole-path system before Ipopt's first iteration) is abandoned by ending the process, between
  // writes: every finished run is on disk already.
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    while (!done && !g_interrupted) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (int i = 0; i < 50 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (done) return;
    const std::lock_guard<std::mutex> hold(writing);
    say_interrupted();
    lock.release();
    std::_Exit(130);
  });
  for (std::size_t pi = 0; pi < problems.size(); ++pi)
    for (const auto& spec : specs) {
      const Problem& p = problems[pi];
      if (g_interrupted) break;
      std::cerr << "[" << runs.size() + 1 << "/" << total << "] " << p.name << " / " << spec.label << " ..."
                << std::flush;
      // With a time limit, each run has a process of its own, killed if it overruns the limit by
      // more than a grace (a whole-path solver inside one long call cannot stop itself).
      std::optional<RunRecord> got;
      if (a.time_limit > 0)
        got = run_in_child([&] { return execute_run(p, spec, ro, a.repeat); },
                           [&](Status s, const std::string& why) { return unmeasured_run(p, spec, a.repeat, s, why); },
                           a.time_limit, kDefaultKillGraceFraction, &g_interrupted);
      else
        got = execute_run(p, spec, ro, a.repeat);
      if (g_interrupted || !got || got->interrupted) break;  // the run in flight was cut short: not a result
      RunRecord run = std::move(*got);
      run.start_optimisation = start_info[pi];
      std::cerr << " " << to_string(run.status) << "\n";
      // Written after every run, atomically: an interruption loses at most the run in flight.
      const std::lock_guard<std::mutex> hold(writing);
      if (!a.out.empty()) store_detail(a.out, run);
      runs.push_back(std::move(run));
      assign_optimum_gaps(runs);  // for the table; new_document does it for the file
      if (!a.out.empty()) write_results_file(a.out, new_document(runs));
    }
  done = true;
  watchdog.join();
  if (g_interrupted) {
    say_interrupted();
    return 130;
  }
  std::cout << markdown_table(runs);
  if (!a.out.empty()) std::cerr << "wrote " << a.out << "\n";
  return 0;
}

struct SuiteArgs {
  std::string suite, out, shard = "1/1";
  int jobs = 1;
  bool rerun = false, retry_failed = false, dry_run = false;
};

int cmd_suite(const SuiteArgs& a) {
  const Suite suite = load_suite(a.suite);  // every problem and method checked before anything runs
  SuiteRunOptions o;
  o.out = a.out;
  o.jobs = a.jobs;
  o.rerun = a.rerun;
  o.retry_failed = a.retry_failed;
  o.shard = parse_shard(a.shard);
  o.progress_bar = isatty(STDERR_FILENO) == 1;
  o.stop = &g_interrupted;
  if (a.dry_run) {
    const SuitePlan plan = plan_suite(suite, o);
    std::cout << "suite " << suite.name << ": " << suite.cells.size() << " cells, shard " << a.shard << ": "
              << plan.to_run.size() << " to run, " << plan.done.size() << " already in "
              << (a.out.empty() ? "(no --out)" : a.out) << "\n";
    std::set<const SuiteCell*> done(plan.done.begin(), plan.done.end());
    for (const SuiteCell& c : suite.cells) {
      if (!in_shard(c, o.shard)) continue;
      std::cout << (done.count(&c) ? "  done  " : "  run   ") << "#" << c.index << "  " << c.key.substr(0, 12) << "  "
                << suite.problems[c.problem].name << "  " << c.spec.label << "  (repeat " << c.repeat
                << (c.series ? ", series" : "")
                << (c.time_limit_s > 0 ? ", limit " + format_number(c.time_limit_s) + " s" : "") << ")\n";
    }
    return 0;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const SuiteOutcome out = run_suite(suite, o);
  // The table of this shard's cells (the file may hold others).
  std::set<std::string> mine;
  for (const SuiteCell& c : suite.cells)
    if (in_shard(c, o.shard)) mine.insert(c.key);
  std::vector<RunRecord> rows;
  for (const RunRecord& r : out.document.runs)
    if (r.cell && mine.count(r.cell->key)) rows.push_back(r);
  std::cout << markdown_table(rows);
  std::cerr << "suite " << suite.name << ": " << out.ran << " cells run (" << out.failed << " not ok), " << out.reused
            << " reused" << (a.out.empty() ? "" : "; results in " + a.out) << "\n";
  if (out.interrupted) {
    std::cerr << "interrupted: the cells in flight are not recorded; the same command resumes\n";
    return 130;
  }
  return 0;
}

// Several results files for one report: joined as by `merge`, with their series; a cell measured
// twice (a suite with series and one without, say) is shown once, the run with series preferred.
ResultsDocument results_for_report(const std::vector<std::string>& files) {
  ResultsDocument doc = merge_results(files, /*with_detail=*/true);
  std::vector<RunRecord> runs;
  std::map<std::string, std::size_t> seen;
  for (RunRecord& r : doc.runs) {
    const std::string id = r.problem_sha256 + "|" + r.method + "|" + r.options.dump();
    auto it = seen.find(id);
    if (it == seen.end()) {
      seen.emplace(id, runs.size());
      runs.push_back(std::move(r));
    } else if (runs[it->second].series.empty() && !r.series.empty()) {
      runs[it->second] = std::move(r);
    }
  }
  doc.runs = std::move(runs);
  return doc;
}

}  // namespace

int rrb::rrbench_main(int argc, char** argv) {
  CLI::App app{"rrbench: redundancy resolution of redundant arms under load-distribution goals"};
  app.require_subcommand(1);
  app.set_version_flag("--version", RRB_VERSION);

  auto* list = app.add_subcommand("list", "List catalogue problems and registered methods with their options");

  RunArgs ra;
  auto* run = app.add_subcommand("run", "Run methods on problems; print the comparison table");
  run->add_option("-p,--problem", ra.problems, "Catalogue problem name (repeatable; default paper-3r)");
  run->add_option("--problem-file", ra.problem_files, "Problem JSON file (repeatable)");
  run->add_option("-m,--method,-s,--solver", ra.methods,
                  "Method with options, NAME[:k=v,...] (repeatable; default every registered method; -s/--solver "
                  "is the old spelling)");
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

  SuiteArgs sa;
  auto* suite =
      app.add_subcommand("suite", "Run a benchmark suite (bench/suites/NAME.json or a file), resuming from --out");
  suite->add_option("suite", sa.suite, "Suite name (rrbench list) or suite file")->required();
  suite->add_option("-j,--jobs", sa.jobs, "Cells at once, each in its own process (timings then not comparable)")
      ->check(CLI::Range(1, 256));
  suite->add_option("--out", sa.out,
                    "Results JSON, rewritten atomically after every cell; cells already in it are not run again");
  suite->add_flag("--rerun", sa.rerun, "Run cells again even when --out has them");
  suite->add_flag("--retry-failed", sa.retry_failed, "Run again the cells --out has with a status other than ok");
  suite->add_option("--shard", sa.shard, "Run slice I of N (cells whose index mod N is I-1), e.g. for a Slurm array");
  suite->add_flag("--dry-run", sa.dry_run, "List the cells that would run, and those already done");

  std::vector<std::string> merge_in;
  std::string merge_out;
  auto* merge =
      app.add_subcommand("merge", "Join results files (shards of a suite) into one; refuses mixed program versions");
  merge->add_option("files", merge_in, "Results files")->required();
  merge->add_option("-o,--out", merge_out, "Merged results file (written atomically)")->required();

  std::vector<std::string> report_in;
  std::string report_out;
  std::string export_in, export_csv;
  auto* exp = app.add_subcommand("export", "Write a results file's runs as CSV, one flat row per run");
  exp->add_option("results", export_in, "Results file")->required();
  exp->add_option("--csv", export_csv, "CSV file to write (atomically)")->required();

  auto* report =
      app.add_subcommand("report", "Write DIR/index.md with tables and gnuplot plots (SVG and PNG) of results");
  report->add_option("results", report_in, "Results files (joined as by merge)")->required();
  report->add_option("--out", report_out, "Report folder (created if missing)")->required();

  int gen_n = 0;
  std::string gen_out;
  auto* gen = app.add_subcommand("gen", "Generate a problem file");
  auto* gen_chain =
      gen->add_subcommand("chain", "An n-link planar chain with gravity, a reachable path and a consistent start");
  gen->require_subcommand(1);
  gen_chain->add_option("--n", gen_n, "Number of links")
      ->required()
      ->check(CLI::Range(kGeneratedChainMinLinks, kGeneratedChainMaxLinks));
  gen_chain->add_option("--out", gen_out, "Problem file to write (atomically); stdout when absent");

  try {
    app.parse(argc, argv);
    if (!std::isfinite(ra.time_limit))
      throw CLI::ValidationError("--time-limit",
                                 "expected a finite number of seconds, found " + std::to_string(ra.time_limit));
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as for every other bad input (CLI11's own exit() adds a second).
    std::cerr << "rrbench: command line: " << e.what() << "\n";
    return 2;
  }
  try {
    if (list->parsed()) return cmd_list();
    if (run->parsed()) return cmd_run(ra);
    if (suite->parsed()) return cmd_suite(sa);
    if (merge->parsed()) {
      check_output_folder("-o", merge_out);
      check_not_an_input("-o", merge_out, merge_in);
      const OutputLock lock("-o", merge_out);
      ResultsDocument doc = merge_results(merge_in, /*with_detail=*/true);
      for (RunRecord& r : doc.runs) store_detail(merge_out, r);
      write_results_file(merge_out, doc);
      std::cerr << "merged " << doc.runs.size() << " runs from " << merge_in.size() << " files into " << merge_out
                << " (" << doc.duplicates_dropped << " duplicate cells dropped)\n";
      return 0;
    }
    if (exp->parsed()) {
      check_output_folder("--csv", export_csv);
      check_not_an_input("--csv", export_csv, {export_in});
      const OutputLock lock("--csv", export_csv);
      const ResultsDocument doc = read_results_file(export_in);
      write_file_atomically(export_csv, runs_csv(doc.runs, doc.provenance));
      std::cerr << "wrote " << doc.runs.size() << " runs to " << export_csv << "\n";
      return 0;
    }
    if (report->parsed()) {
      std::error_code ec;
      if (std::filesystem::exists(report_out, ec) && !std::filesystem::is_directory(report_out, ec))
        throw InputError("command line", "--out " + report_out, "a folder (created if missing)", "an existing file");
      const ResultsDocument doc = results_for_report(report_in);
      std::string name;
      for (const auto& f : report_in) name += (name.empty() ? "" : ", ") + std::filesystem::path(f).filename().string();
      std::filesystem::create_directories(report_out);
      write_report(doc, name, report_out);
      std::cerr << "wrote " << (std::filesystem::path(report_out) / "index.md").string() << "\n";
      return 0;
    }
    if (gen_chain->parsed()) {
      if (!gen_out.empty()) check_output_folder("--out", gen_out);
      const OutputLock lock("--out", gen_out);
      const std::string text = generate_chain_json(gen_n).dump(2) + "\n";
      if (gen_out.empty())
        std::cout << text;
      else
        write_file_atomically(gen_out, text);
      return 0;
    }
    if (note->parsed()) {
      if (!note_out.empty()) check_output_folder("--out", note_out);
      const OutputLock lock("--out", note_out);
      const std::string text = paper_note();
      if (note_out.empty())
        std::cout << text;
      else
        write_file_atomically(note_out, text);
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
