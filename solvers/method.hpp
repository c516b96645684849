// The one solver interface and the registry of methods by name.
//
// A local method gives q_ddot and tau at a state; the shared rollout (bench/rollout.hpp) integrates
// it with RK4, calling evaluate() at every stage. A stateful method (TMA's reference torques, a sign
// pattern) changes its mode only in begin_step(), which the rollout calls once at the start of each
// step, so all four stages of a step see the same mode.
//
// Adding a method: one .cpp file in solvers/ with an Options struct (see options.hpp), a class
// deriving from LocalMethod with a constructor taking the Options, and one line
//     RRB_REGISTER_LOCAL_METHOD(MyMethod, "my-method", "one-line summary");
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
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

enum class MethodKind { local, whole_path };

struct MethodInfo {
  std::string name, summary;
  MethodKind kind = MethodKind::local;
  bool exact_tracking = true;  // J q_ddot = b at every stage (false: approximate by design)
  std::vector<OptionDoc> options;
};

// A method made from options: the instance and every option value, defaults included.
struct MadeMethod {
  std::unique_ptr<LocalMethod> method;
  nlohmann::json options;
};

class MethodRegistry {
 public:
  using LocalFactory = std::function<MadeMethod(const OptionText&)>;
  void add(MethodInfo info, LocalFactory make);
  // All methods, sorted by name.
  std::vector<MethodInfo> list() const;
  bool contains(const std::string& name) const;
  // Throws std::out_of_range for an unknown name and OptionError for a bad option.
  MadeMethod make(const std::string& name, const OptionText& options) const;

 private:
  struct Entry {
    MethodInfo info;
    LocalFactory make;
  };
  std::vector<Entry> entries_;
};

MethodRegistry& method_registry();

template <class M>
struct LocalMethodRegistration {
  LocalMethodRegistration(const char* name, const char* summary) {
    using O = typename M::Options;
    static const OptionBinder<O> binder = [] {
      OptionBinder<O> b;
      O::declare(b);
      return b;
    }();
    // A method that tracks only approximately says so with `static constexpr bool kExactTracking = false;`.
    bool exact = true;
    if constexpr (requires { M::kExactTracking; }) exact = M::kExactTracking;
    method_registry().add({name, summary, MethodKind::local, exact, binder.docs()},
                          [](const OptionText& text) {
                            const O o = binder.parse(text);
                            return MadeMethod{std::make_unique<M>(o), binder.to_json(o)};
                          });
  }
};

#define RRB_REGISTER_LOCAL_METHOD(Class, name, summary) \
  static const ::rrb::LocalMethodRegistration<Class> rrb_registration_##Class(name, summary)

}  // namespace rrb
