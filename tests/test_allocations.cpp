// The hot loop allocates nothing: a closed-form method's step (begin_step, then four stages of
// evaluate_stage and evaluate) once warm, on tasks of m = 2 (generated planar chains), 3 and 6 rows
// (the Panda's position and pose tasks), and the rollout's own loop. Also checks the
// allocation-free linear algebra that replaced allocating Eigen calls against those calls.
//
// This binary replaces the global operator new and delete, and the C allocator (malloc, calloc,
// realloc and the aligned variants, forwarded to glibc's __libc_* entry points), with counting
// versions: Eigen's dynamic matrices allocate through std::malloc, not operator new, so counting
// new alone would miss them. Counting is on only inside the measured loops. Set RRB_ALLOC_TRACE=1 to
// print a backtrace of each counted allocation (to find where it comes from).
//
// Under AddressSanitizer (make sanitize) the sanitizer owns the allocator: no replacement is
// compiled and the tests are skipped.
//
// Every method that declares the null-space `damping` option is also tested with damping=1, which
// takes the damping branch of its step.
//
// Methods left out, by name: ipopt-inf-local and nlopt-inf-local, which call external solvers
// (Ipopt, NLopt) that allocate inside. Every other registered local method is tested, including
// any added later; lp-inf-local is covered when it is registered.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <set>
#include <string>
#include <vector>

#include <Eigen/QR>
#include <random>

#include "bench/run/rollout.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/load_measures.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/method.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define RRB_COUNT_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define RRB_COUNT_ALLOCATIONS 0
#endif
#endif
#ifndef RRB_COUNT_ALLOCATIONS
#define RRB_COUNT_ALLOCATIONS 1
#endif

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0}, g_malloc_calls{0};
bool g_trace = false;

}  // namespace

#if RRB_COUNT_ALLOCATIONS
#include <execinfo.h>
#include <unistd.h>

#include <cstdio>

extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {

thread_local bool t_in_trace = false;

void trace() {
  if (!g_trace || t_in_trace) return;
  t_in_trace = true;  // backtrace() may allocate the first time (it loads libgcc_s)
  void* frames[32];
  const int k = backtrace(frames, 32);
  static const char kLine[] = "---- allocation while counting:\n";
  (void)!write(2, kLine, sizeof kLine - 1);
  backtrace_symbols_fd(frames, k, 2);
  t_in_trace = false;
}

void note(std::atomic<long>& calls) {
  if (g_counting.load(std::memory_order_relaxed) && !t_in_trace) {
    calls.fetch_add(1, std::memory_order_relaxed);
    trace();
  }
}

void* counted_new(std::size_t n, std::size_t align = 0) {
  note(g_new_calls);
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? __libc_memalign(align, n) : __libc_malloc(n);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

extern "C" {
void* malloc(std::size_t n) noexcept {
  note(g_malloc_calls);
  return __libc_malloc(n);
}
void free(void* p) noexcept { __libc_free(p); }
void* calloc(std::size_t k, std::size_t n) noexcept {
  note(g_malloc_calls);
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  note(g_malloc_calls);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  note(g_malloc_calls);
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  note(g_malloc_calls);
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  note(g_malloc_calls);
  void* p = __libc_memalign(align, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_new(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n, static_cast<std::size_t>(a));
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
#endif  // RRB_COUNT_ALLOCATIONS

namespace rrb {
namespace {

// Allocations made between construction and stop() (or destruction).
class Counting {
 public:
  Counting() {
    g_new_calls = 0;
    g_malloc_calls = 0;
    g_counting = true;
  }
  ~Counting() { stop(); }
  void stop() {
    if (!g_counting) return;
    g_counting = false;
    news_ = g_new_calls;
    mallocs_ = g_malloc_calls;
  }
  long news() const { return news_; }
  long mallocs() const { return mallocs_; }

 private:
  long news_ = 0, mallocs_ = 0;
};

// Keeps the compiler from eliding an allocation whose result is otherwise unused.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

// Left out, with the reason (see the header comment).
const std::set<std::string> kExcluded = {"ipopt-inf-local", "nlopt-inf-local"};

std::vector<std::string> tested_methods() {
  std::vector<std::string> v;
  for (const auto& m : method_registry().list())
    if (m.kind == MethodKind::local && !kExcluded.count(m.name)) v.push_back(m.name);
  return v;
}

// Steps a method as the rollout does (classic RK4, begin_step at the first stage, evaluate_stage
// before every evaluate), from a node of the problem's grid: along the path, or (advance = false)
// from the same state every time, so that a stateful method keeps its mode.
class Stepper {
 public:
  Stepper(const Problem& p, LocalMethod& m)
      : p_(p),
        m_(m),
        nodes_(rollout_nodes(p)),
        ws_(p.robot),
        s_(p),
        q_(p.q0),
        qd_(p.qd0),
        a1_(n()),
        a2_(n()),
        a3_(n()),
        a4_(n()),
        tau_(n()),
        tau_stage_(n()),
        qs_(n()),
        qds_(n()) {}

  // Moves to node k with state (q, qd).
  void set_state(int k, const VectorXd& q, const VectorXd& qd) {
    k_ = k;
    q_ = q;
    qd_ = qd;
  }
  int steps_left() const { return static_cast<int>(nodes_.size()) - 1 - k_; }
  // One step; on failure the state is left where it was and the result says why.
  StepResult step(bool advance = true) {
    const double t0 = nodes_[static_cast<std::size_t>(k_)], h = nodes_[static_cast<std::size_t>(k_) + 1] - t0;
    const int piece = p_.path->piece_at(t0 + 0.5 * h);
    evaluate_stage(p_, t0, piece, q_, qd_, ws_, s_);
    if (StepResult r = m_.begin_step(s_, events_); !r.ok()) return r;
    if (StepResult r = m_.evaluate(s_, a1_, tau_); !r.ok()) return r;
    qs_ = q_ + 0.5 * h * qd_;
    qds_ = qd_ + 0.5 * h * a1_;
    evaluate_stage(p_, t0 + 0.5 * h, piece, qs_, qds_, ws_, s_);
    if (StepResult r = m_.evaluate(s_, a2_, tau_stage_); !r.ok()) return r;
    qs_ = q_ + 0.5 * h * qds_;
    qds_ = qd_ + 0.5 * h * a2_;
    evaluate_stage(p_, t0 + 0.5 * h, piece, qs_, qds_, ws_, s_);
    if (StepResult r = m_.evaluate(s_, a3_, tau_stage_); !r.ok()) return r;
    qs_ = q_ + h * qds_;
    qds_ = qd_ + h * a3_;
    evaluate_stage(p_, t0 + h, piece, qs_, qds_, ws_, s_);
    if (StepResult r = m_.evaluate(s_, a4_, tau_stage_); !r.ok()) return r;
    if (!advance) return {};
    q_ += h * qd_ + (h * h / 6.0) * (a1_ + a2_ + a3_);
    qd_ += (h / 6.0) * (a1_ + 2.0 * a2_ + 2.0 * a3_ + a4_);
    ++k_;
    return {};
  }
  std::size_t events() const { return events_.size(); }
  double t() const { return nodes_[static_cast<std::size_t>(k_)]; }

 private:
  int n() const { return p_.robot.dof(); }
  const Problem& p_;
  LocalMethod& m_;
  std::vector<double> nodes_;
  RobotWorkspace ws_;
  StageData s_;
  EventLog events_;
  VectorXd q_, qd_, a1_, a2_, a3_, a4_, tau_, tau_stage_, qs_, qds_;
  int k_ = 0;
};

long allocations() { return g_new_calls + g_malloc_calls; }

struct Case {
  std::string method;
  int n;
  OptionText options;   // {} or {damping: 1}
  std::string problem;  // a catalogue problem (an arm's task of m = 3 or 6 rows), else the generated chain of n
};

Problem case_problem(const Case& c) { return c.problem.empty() ? generate_chain(c.n) : load_catalogue_problem(c.problem); }

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.method << (c.options.empty() ? "" : ":damping=1") << " on "
      << (c.problem.empty() ? "chain-" + std::to_string(c.n) + "-gen" : c.problem);
}

bool declares_damping(const std::string& method) {
  for (const auto& m : method_registry().list())
    if (m.name == method)
      for (const auto& o : m.options)
        if (o.name == "damping") return true;
  return false;
}

std::vector<Case> cases() {
  std::vector<Case> v;
  for (const auto& m : tested_methods())
  {
    for (int n : {3, 4, 8}) {  // planar chains: m = 2
      v.push_back({m, n, {}, ""});
      if (declares_damping(m)) v.push_back({m, n, {{"damping", "1"}}, ""});
    }
    // m = 3 and 6. TMA modifies (logs an event) at nearly every step on the arms, which leaves too
    // few quiet steps to count; its steps without a modification are counted on the chains.
    if (m != "tma")
      for (const char* arm : {"panda-line", "panda-pose-line"}) v.push_back({m, 7, {}, arm});
  }
  return v;
}

class StepAllocations : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    if (!RRB_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocator replaced by a sanitizer";
    g_trace = std::getenv("RRB_ALLOC_TRACE") != nullptr;
  }
};

constexpr int kWarm = 10, kSteps = 1000;

// Along the first second of the generated chain's path, after 10 steps of warm-up: no allocation
// in any step in which the method keeps its mode. A step in which it changes mode (TMA's
// modification or plan, a sign change of weighted-pinv) logs an event, which allocates by design,
// and is left out of the count; so is the step at which a method stops (its message allocates):
// several methods diverge or meet a singularity on these chains within the second (TMA's eq. 7 on
// chain-8-gen at 0.48 s, the null-space methods' whiplash), which is theirs to report.
TEST_P(StepAllocations, NoneAlongThePathOnceWarm) {
  const Case c = GetParam();
  const Problem p = case_problem(c);
  MadeMethod m = method_registry().make(c.method, c.options);
  m.method->reset(p);
  Stepper stepper(p, *m.method);
  ASSERT_GE(stepper.steps_left(), kWarm + kSteps);
  for (int k = 0; k < kWarm; ++k) {
    const StepResult r = stepper.step();
    ASSERT_TRUE(r.ok()) << r.message;
  }
  long quiet_allocations = 0;
  int quiet_steps = 0, mode_steps = 0;
  bool stopped = false;
  {
    Counting count;
    for (int k = 0; k < kSteps; ++k) {
      const long before = allocations();
      const std::size_t events = stepper.events();
      if (!stepper.step().ok()) {
        stopped = true;
        break;
      }
      if (stepper.events() != events) {
        ++mode_steps;
        continue;
      }
      ++quiet_steps;
      quiet_allocations += allocations() - before;
    }
  }
  RecordProperty("counted_steps", quiet_steps);
  RecordProperty("mode_change_steps", mode_steps);
  RecordProperty("stopped_early", stopped ? "yes" : "no");
  EXPECT_GE(quiet_steps, 100) << "too few steps counted to mean anything";
  EXPECT_EQ(quiet_allocations, 0) << "allocations in " << quiet_steps << " steps without a mode change";
}

// 1000 steps from one state, the latest node in the first 0.3 s of an hs-pinv rollout at which the
// minimum-norm torques lie in TMA's default band (r = 0.23): TMA plans there without a modification
// and, at the same state, stays in the band. No method may log an event (a change of mode) in the
// counted steps, TMA's modification and re-plan counts must stay at 0, and nothing may allocate.
TEST_P(StepAllocations, NoneAtAStateInTmasBand) {
  const Case c = GetParam();
  if (!c.problem.empty()) GTEST_SKIP() << "the in-band state is a generated chain's; the arms are checked along their path";
  const Problem p = generate_chain(c.n);
  int node = 0;
  VectorXd q, qd;
  {
    MadeMethod ref = method_registry().make("hs-pinv", {});
    ref.method->reset(p);
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r = rollout(p, *ref.method, o);
    ASSERT_EQ(r.status, Status::ok) << r.message;
    for (std::size_t k = 0; k + 1 < r.series.t.size() && r.series.t[k] <= 0.3; ++k)
      if (in_band(r.series.tau_norm.col(static_cast<Eigen::Index>(k)), 0.23)) node = static_cast<int>(k);
    ASSERT_GT(node, 0) << "no state in the band after the start";
    q = r.series.q.col(node);
    qd = r.series.qd.col(node);
  }
  MadeMethod m = method_registry().make(c.method, c.options);
  m.method->reset(p);
  Stepper stepper(p, *m.method);
  stepper.set_state(node, q, qd);
  for (int k = 0; k < kWarm; ++k) {
    const StepResult r = stepper.step(false);
    ASSERT_TRUE(r.ok()) << r.message;
  }
  const std::size_t events_before = stepper.events();
  StepResult failed;
  Counting count;
  for (int k = 0; k < kSteps && failed.ok(); ++k) failed = stepper.step(false);
  count.stop();
  ASSERT_TRUE(failed.ok()) << "t = " << stepper.t() << " s: " << failed.message;
  // Every change of mode logs an event (counters such as solves may grow: they are no mode).
  EXPECT_EQ(stepper.events(), events_before) << "the method changed mode during the counted steps";
  if (c.method == "tma") {
    EXPECT_EQ(m.method->counters().at("modifications"), 0);
    EXPECT_EQ(m.method->counters().at("replans"), 0);
  }
  EXPECT_EQ(count.news(), 0) << "operator new calls in " << kSteps << " steps";
  EXPECT_EQ(count.mallocs(), 0) << "malloc-family calls in " << kSteps << " steps";
}

INSTANTIATE_TEST_SUITE_P(Registry, StepAllocations, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string s = i.param.method + "_n" + std::to_string(i.param.n) +
                                           (i.param.options.empty() ? "" : "_damping") +
                                           (i.param.problem.empty() ? "" : "_" + i.param.problem);
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

TEST(StepAllocations, ExclusionsAreRegisteredLocalMethods) {
  // An exclusion that no longer names a local method is stale: remove it.
  for (const auto& name : kExcluded) {
    ASSERT_TRUE(method_registry().contains(name)) << name;
    bool local = false;
    for (const auto& m : method_registry().list())
      if (m.name == name) local = m.kind == MethodKind::local;
    EXPECT_TRUE(local) << name;
  }
  // The counting allocator sees allocations at all (so a zero above means something).
  if (!RRB_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocator replaced by a sanitizer";
  Counting count;
  auto* v = new std::vector<double>(100);  // operator new for the object and for its buffer
  escape(v);
  delete v;
  auto* e = new Eigen::VectorXd(100);  // operator new for the object, malloc for its data
  escape(e);
  delete e;
  count.stop();
  EXPECT_EQ(count.news(), 3);
  EXPECT_EQ(count.mallocs(), 1);
}

// The allocation-free pieces that replaced Eigen calls in the methods give what Eigen gives:
// LuRcond (TMA's eq. 7 condition estimate) against PartialPivLU::rcond(), PivotedQR (the least
// squares of weighted-pinv and of the Hollerbach-Suh torque methods) against
// CompleteOrthogonalDecomposition::solve() and ColPivHouseholderQR's rank, on random matrices.
TEST(AllocationFreeLinearAlgebra, MatchesEigen) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int n = 1; n <= 12; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (Eigen::Index k = 0; k < A.size(); ++k) A.data()[k] = g(rng);
      if (trial % 4 == 0) A.col(0) *= 1e-6;  // ill-conditioned too
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
      LuRcond rc(n);
      const double mine = rc.estimate(lu, A.cwiseAbs().colwise().sum().maxCoeff()), eigen = lu.rcond();
      EXPECT_NEAR(mine, eigen, 1e-13 * eigen) << "n = " << n << ", trial " << trial;

      for (int extra : {0, 1, 3}) {  // square and tall
        Eigen::MatrixXd B(n + extra, n);
        for (Eigen::Index k = 0; k < B.size(); ++k) B.data()[k] = g(rng);
        if (trial % 3 == 1) B.col(n - 1) *= 1e-5;  // badly scaled columns
        Eigen::VectorXd b(n + extra), x(n), work(n + extra);
        for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = g(rng);
        PivotedQR qr(n + extra, n);
        qr.compute(B);
        ASSERT_EQ(qr.rank(1e-12), n);
        for (int k = 1; k < n; ++k)
          EXPECT_LE(qr.abs_diagonal(k), (1.0 + 1e-14) * qr.abs_diagonal(k - 1)) << "pivots must not grow";
        qr.least_squares(b, work, x);
        const Eigen::VectorXd ref = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(B).solve(b);
        EXPECT_LT((x - ref).norm(), 1e-12 * (1.0 + ref.norm())) << "n = " << n << ", trial " << trial;
        // Q is orthogonal: Q^T Q b = b, and its last columns are orthonormal and orthogonal to B.
        work = b;
        qr.apply_qt(work);
        qr.apply_q(work);
        EXPECT_LT((work - b).norm(), 1e-13 * b.norm());
        if (extra > 0) {
          Eigen::MatrixXd Z(n + extra, extra);
          qr.complement_basis(Z);
          EXPECT_LT((Z.transpose() * Z - Eigen::MatrixXd::Identity(extra, extra)).norm(), 1e-14);
          EXPECT_LT((B.transpose() * Z).norm(), 1e-13 * B.norm());
        }
      }

      // The rank at a threshold, as ColPivHouseholderQR counts it, of a matrix of rank n - 1.
      if (n > 1) {
        Eigen::MatrixXd C(n + 2, n);
        for (Eigen::Index k = 0; k < C.size(); ++k) C.data()[k] = g(rng);
        C.col(trial % n) = C.col((trial + 1) % n) * 0.5 - C.col((trial + 2) % n) * (n > 2 ? 2.0 : 0.0);
        PivotedQR qr(n + 2, n);
        qr.compute(C);
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> eigen_qr(C);
        eigen_qr.setThreshold(1e-9);
        EXPECT_EQ(qr.rank(1e-9), eigen_qr.rank()) << "n = " << n << ", trial " << trial;
        EXPECT_EQ(qr.rank(1e-9), n - 1) << "n = " << n << ", trial " << trial;
        EXPECT_LT(qr.diagonal_ratio(), 1e-12);
      }
    }
}

// The rollout's own loop: a run of twice the steps makes no more allocations (the setup's are a
// fixed number). hs-pinv allocates nothing per step (above), so any growth is the rollout's.
RunRecord timed_rollout(const Problem& p, double duration, bool series, long& news, long& mallocs) {
  nlohmann::json j = p.content;
  j["duration"] = duration;
  // The same path, cut short: a line or circle keeps its own span.
  if (j["path"]["type"] != "piecewise-polynomial" && !j["path"].contains("t1")) j["path"]["t1"] = p.duration;
  const Problem q = parse_problem(j, p.source);
  MadeMethod m = method_registry().make("hs-pinv", {});
  m.method->reset(q);
  RolloutOptions o;
  o.record_series = series;
  Counting count;
  RunRecord r = rollout(q, *m.method, o);
  count.stop();
  news = count.news();
  mallocs = count.mallocs();
  return r;
}

class RolloutAllocations : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    if (!RRB_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocator replaced by a sanitizer";
    g_trace = std::getenv("RRB_ALLOC_TRACE") != nullptr;
  }
};

TEST_P(RolloutAllocations, DoNotGrowWithTheNumberOfSteps) {
  const bool series = GetParam();
  // A circle (generated), a line (chain-4-gravity) and the paper's two segments (both runs cross
  // their breakpoint at t = 0.447 s, which the node grid holds).
  const std::vector<std::pair<Problem, std::pair<double, double>>> runs = {
      {generate_chain(4), {0.5, 1.0}},
      {load_catalogue_problem("chain-4-gravity"), {0.5, 1.0}},
      {load_catalogue_problem("paper-3r"), {0.46, 0.894}}};
  for (const auto& [p, durations] : runs) {
    long news1 = 0, mallocs1 = 0, news2 = 0, mallocs2 = 0;
    const RunRecord a = timed_rollout(p, durations.first, series, news1, mallocs1);
    const RunRecord b = timed_rollout(p, durations.second, series, news2, mallocs2);
    ASSERT_EQ(a.status, Status::ok) << a.message;
    ASSERT_EQ(b.status, Status::ok) << b.message;
    ASSERT_GE(b.summary.steps, a.summary.steps + 400);
    EXPECT_EQ(news2, news1) << p.name << ": operator new calls grow with the steps";
    EXPECT_EQ(mallocs2, mallocs1) << p.name << ": malloc calls grow with the steps";
  }
}

INSTANTIATE_TEST_SUITE_P(Series, RolloutAllocations, ::testing::Bool(), [](const ::testing::TestParamInfo<bool>& i) {
  return std::string(i.param ? "with_series" : "summary_only");
});

}  // namespace
}  // namespace rrb
