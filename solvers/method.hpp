// The one solver interface and the registry of methods by name.
//
// A local method gives q_ddot and tau at a state; the shared rollout (bench/run/rollout.hpp) integrates
// it with RK4, calling evaluate() at every stage. A stateful method (TMA's reference torques, a sign
// pattern) changes its mode only in begin_step(), which the rollout calls once at the start of each
// step, so all four stages of a step see the same mode.
//
// Adding a method: one .cpp file in solvers/methods/ with an Options struct (see options.hpp), a class
// deriving from LocalMethod with a constructor taking the Options, and one line
//     RRB_REGISTER_LOCAL_METHOD(MyMethod, "my-method", "one-line summary");
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "solvers/options.hpp"
#include "solvers/stage.hpp"
#include "solvers/status.hpp"

namespace rrb {

// Something a method did that the results should show (e.g. a TMA modification).
struct Event {
  double t = 0.0;
  std::string type;
  nlohmann::json data = nlohmann::json::object();
};
using EventLog = std::vector<Event>;

class LocalMethod {
 public:
  virtual ~LocalMethod() = default;
  // Called once before a rollout, with the problem it will run on: size buffers here.
  virtual void reset(const Problem& problem) = 0;
  // Called at the first stage of every step, before evaluate(); the only place to change mode.
  virtual StepResult begin_step(const StageData& /*s*/, EventLog& /*events*/) { return {}; }
  // q_ddot (n) and tau (n) at one stage, in the current mode. Must not allocate once warm.
  virtual StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) = 0;
  // Method counters for the results, e.g. {"modifications": 3}.
  virtual nlohmann::json counters() const { return nlohmann::json::object(); }
};

// A whole-path result: the state, acceleration and torque at given times (typically the
// transcription's nodes), which the runner measures exactly as it measures a rollout.
struct Trajectory {
  std::vector<double> t;     // s, increasing, from 0 to the problem's duration
  MatrixXd q, qd, qdd, tau;  // n x t.size()
};

struct PathResult {
  Status status = Status::ok;
  std::string message;
  Trajectory trajectory;  // may be empty when the method failed
  EventLog events;
  nlohmann::json counters = nlohmann::json::object();  // e.g. iterations, constraint violation
};

// What the runner offers a whole-path method: a local method's trajectory for initialisation, and
// the run's limits, which the method honours while it works (an optimiser's per-iteration callback).
struct PathContext {
  // Rolls out a local method given as "name[:k=v,...]"; an empty trajectory if it fails early (or
  // is stopped or runs out of time: the rollout keeps to the limits below).
  std::function<Trajectory(const std::string& spec)> rollout_local;
  // Polled; once it reads true, solve() should return at once (the runner abandons the run).
  const std::atomic<bool>* stop = nullptr;
  // Wall-clock seconds from the call of solve() (0: none); past them, return with Status::time_limit.
  double time_limit_s = 0.0;
};

// A method that plans the whole path at once (direct transcription and the like).
class PathMethod {
 public:
  virtual ~PathMethod() = default;
  virtual PathResult solve(const Problem& problem, const PathContext& context) = 0;
};

enum class MethodKind { local, whole_path };

// Which line of work a method comes from, for grouping in reports: the paper's algorithms,
// Hollerbach and Suh's local torque optimisation and its relatives, and optimisation-based
// formulations (local or over the whole path). A method says which with
// `static constexpr MethodFamily kFamily = MethodFamily::...;` (default: other).
enum class MethodFamily { paper, hollerbach_suh, optimisation, other };
std::string_view to_string(MethodFamily f);

struct MethodInfo {
  std::string name, summary;
  MethodKind kind = MethodKind::local;
  MethodFamily family = MethodFamily::other;
  bool exact_tracking = true;  // J q_ddot = b at every stage (false: approximate by design)
  std::vector<OptionDoc> options;
};

// A method made from options: the instance and every option value, defaults included.
struct MadeMethod {
  std::unique_ptr<LocalMethod> method;      // set for a local method
  std::unique_ptr<PathMethod> path_method;  // set for a whole-path method
  nlohmann::json options;
};

// A method name the registry does not know.
class UnknownMethodError : public std::invalid_argument {
 public:
  UnknownMethodError(std::string name, std::string known);
  const std::string& name() const { return name_; }
  const std::string& known() const { return known_; }  // the registered names, comma-separated

 private:
  std::string name_, known_;
};

class MethodRegistry {
 public:
  using Factory = std::function<MadeMethod(const OptionText&)>;
  void add(MethodInfo info, Factory make);
  // All methods, sorted by name.
  std::vector<MethodInfo> list() const;
  bool contains(const std::string& name) const;
  // Throws UnknownMethodError for an unknown name and OptionError for a bad option.
  MadeMethod make(const std::string& name, const OptionText& options) const;

 private:
  struct Entry {
    MethodInfo info;
    Factory make;
  };
  std::vector<Entry> entries_;
};

MethodRegistry& method_registry();

// Registers M (a LocalMethod or a PathMethod with `using Options = ...` and a constructor taking
// them) under `name`.
template <class M>
struct MethodRegistration {
  MethodRegistration(const char* name, const char* summary) {
    using O = typename M::Options;
    static const OptionBinder<O> binder = [] {
      OptionBinder<O> b;
      O::declare(b);
      return b;
    }();
    constexpr bool whole_path = std::is_base_of_v<PathMethod, M>;
    // A method that tracks only approximately says so with `static constexpr bool kExactTracking = false;`.
    bool exact = true;
    if constexpr (requires { M::kExactTracking; }) exact = M::kExactTracking;
    MethodFamily family = MethodFamily::other;
    if constexpr (requires { M::kFamily; }) family = M::kFamily;
    method_registry().add(
        {name, summary, whole_path ? MethodKind::whole_path : MethodKind::local, family, exact, binder.docs()},
        [](const OptionText& text) {
          const O o = binder.parse(text);
          MadeMethod made;
          if constexpr (whole_path)
            made.path_method = std::make_unique<M>(o);
          else
            made.method = std::make_unique<M>(o);
          made.options = binder.to_json(o);
          return made;
        });
  }
};

#define RRB_REGISTER_LOCAL_METHOD(Class, name, summary) \
  static const ::rrb::MethodRegistration<Class> rrb_registration_##Class(name, summary)
#define RRB_REGISTER_PATH_METHOD(Class, name, summary) \
  static const ::rrb::MethodRegistration<Class> rrb_registration_##Class(name, summary)

}  // namespace rrb
