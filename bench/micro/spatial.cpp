// Micro-benchmarks of the spatial model (problems/model/) against KDL and MuJoCo on the Panda and
// the iiwa (problems/robots/): inverse dynamics, M, J with J_dot q_dot, and the full stage (M, h,
// J, J_dot q_dot and a Cholesky factorisation of M), each engine with its cheapest call sequence
// for the same quantities:
//   ours    inverse_dynamics; mass_matrix; jacobian_with_dot; evaluate_stage + Cholesky
//           (solvers/kernels/linalg.hpp, the factorisation the methods apply to the stage's M).
//   KDL     ChainIdSolver_RNE; ChainDynParam::JntToMass; ChainJntToJacSolver + ChainJntToJacDotSolver;
//           JntToMass, RNE at q_ddot = 0 for h (one pass, cheaper than Coriolis + gravity), the two
//           Jacobian solvers and the same Cholesky (KDL has none).
//   MuJoCo  mj_kinematics, mj_comPos, mj_comVel, mj_rne; mj_kinematics, mj_comPos, mj_crb, mj_fullM;
//           mj_kinematics, mj_comPos, mj_comVel, mj_jac, mj_rnePostConstraint and
//           mj_objectAcceleration (MuJoCo 2.2 has no J_dot call: the last body's acceleration at
//           q_ddot = 0 is the same work); the stage: mj_kinematics, mj_comPos, mj_crb, mj_factorM
//           (its own sparse LDL^T), mj_comVel, mj_rne and the Jacobian calls.
// Each benchmark also times its loop in thread CPU time (a shared machine disturbs it far less than
// wall time) and keeps the lowest over its runs and repetitions; at exit the table of ns per call and
// the ratios KDL/ours and MuJoCo/ours is printed (only for the benchmarks that ran).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "problems/model/urdf.hpp"
#include "solvers/kernels/linalg.hpp"
#include "tests/kdl_chain.hpp"

namespace rrb {
namespace {

struct ArmFiles {
  const char* name;
  const char* file;
  const char* base;
  const char* tip;
};
const ArmFiles kArms[] = {{"panda", "problems/robots/panda.urdf", "panda_link0", "panda_link7"},
                          {"iiwa14", "problems/robots/iiwa14.urdf", "base", "iiwa_link_7"}};
const char* const kPieces[] = {"inverse_dynamics", "M", "J+Jdqd", "stage"};
const char* const kEngines[] = {"ours", "KDL", "MuJoCo"};
const Eigen::Vector3d kOffset(0.0, 0.0, 0.107);

// ns per call by benchmark name; the table is printed when the program ends.
struct Table {
  std::map<std::string, double> ns;
  ~Table() {
    if (ns.empty()) return;
    std::printf("\n== Spatial model against KDL and MuJoCo, CPU ns per call (lowest run) ==\n");
    std::printf("  %-8s %-17s %10s %10s %10s %10s %12s\n", "arm", "call", "ours", "KDL", "MuJoCo", "KDL/ours",
                "MuJoCo/ours");
    for (const ArmFiles& a : kArms)
      for (const char* p : kPieces) {
        const auto get = [&](const char* e) {
          const auto it = ns.find(std::string("spatial/") + a.name + "/" + p + "/" + e);
          return it == ns.end() ? std::nan("") : it->second;
        };
        const double o = get("ours"), k = get("KDL"), m = get("MuJoCo");
        std::printf("  %-8s %-17s %10.1f %10.1f %10.1f %10.2f %12.2f\n", a.name, p, o, k, m, k / o, m / o);
      }
  }
};
Table& table() {
  static Table t;
  return t;
}

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The three engines' models of one arm and a random state.
struct Engines {
  explicit Engines(const ArmFiles& a)
      : path(std::string(RRB_SOURCE_DIR) + "/" + a.file),
        chain(read_urdf_chain(path, a.base, a.tip, kOffset, Eigen::Vector3d(0, 0, -9.81))),
        ws(chain),
        stage(chain.dof()),
        kdl(testing::kdl_chain(read_text(path), a.base, a.tip, kOffset)),
        n(chain.dof()) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    q = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    qd = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    qdd = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    // MuJoCo reads the same URDF; the <mujoco> element keeps the file's inertials.
    std::string xml = read_text(path);
    xml.insert(xml.find('>', xml.find("<robot")) + 1,
               "<mujoco><compiler discardvisual=\"true\" balanceinertia=\"false\"/></mujoco>");
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    mj_makeEmptyFileVFS(vfs.get(), "arm.urdf", static_cast<int>(xml.size()));
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "arm.urdf")], xml.data(), xml.size());
    char err[1000] = "";
    m = mj_loadXML("arm.urdf", vfs.get(), err, sizeof(err));
    mj_deleteVFS(vfs.get());
    if (!m) throw std::runtime_error(err);
    d = mj_makeData(m);
    for (int i = 0; i < n; ++i) {  // the URDF's joint order is MuJoCo's for these serial arms
      d->qpos[i] = q[i];
      d->qvel[i] = qd[i];
      d->qacc[i] = qdd[i];
    }
    body = m->jnt_bodyid[m->njnt - 1];
  }
  ~Engines() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Engines(const Engines&) = delete;
  Engines& operator=(const Engines&) = delete;

  std::string path;
  SpatialChain chain;
  SpatialWorkspace ws;
  SpatialStage stage;
  KDL::Chain kdl;
  int n;
  Eigen::VectorXd q, qd, qdd;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int body = 0;
};

Engines& engines(int arm) {
  static std::unique_ptr<Engines> e[2];
  if (!e[arm]) e[arm] = std::make_unique<Engines>(kArms[arm]);
  return *e[arm];
}

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

// Runs f in the benchmark loop and keeps the lowest thread CPU time per call over the runs of
// this benchmark (Google Benchmark's own runs and repetitions).
template <class F>
void timed(benchmark::State& state, const std::string& name, F&& f) {
  const double t0 = thread_cpu_ns();
  for (auto _ : state) f();
  const double t1 = thread_cpu_ns();
  if (state.iterations() < 1000) return;  // the estimation runs
  const double ns = (t1 - t0) / static_cast<double>(state.iterations());
  const auto it = table().ns.find(name);
  if (it == table().ns.end() || ns < it->second) table().ns[name] = ns;
}

void bm_ours(benchmark::State& state, const std::string& name, int arm, int piece) {
  Engines& e = engines(arm);
  Eigen::VectorXd tau(e.n);
  Eigen::MatrixXd M(e.n, e.n);
  Matrix6Xd J(6, e.n);
  Vector6d a;
  Cholesky llt(e.n);
  timed(state, name, [&] {
    switch (piece) {
      case 0:
        inverse_dynamics(e.chain, e.q, e.qd, e.qdd, e.ws, tau);
        benchmark::DoNotOptimize(tau.data());
        break;
      case 1:
        mass_matrix(e.chain, e.q, e.ws, M);
        benchmark::DoNotOptimize(M.data());
        break;
      case 2:
        jacobian_with_dot(e.chain, e.q, e.qd, e.ws, J, a);
        benchmark::DoNotOptimize(a.data());
        break;
      default:
        evaluate_stage(e.chain, e.q, e.qd, e.ws, e.stage);
        llt.compute(e.stage.M);
        benchmark::DoNotOptimize(llt.matrixLLT().data());
    }
    benchmark::ClobberMemory();
  });
}

void bm_kdl(benchmark::State& state, const std::string& name, int arm, int piece) {
  Engines& e = engines(arm);
  const KDL::Vector g(0, 0, -9.81);
  KDL::ChainDynParam dyn(e.kdl, g);
  KDL::ChainIdSolver_RNE rne(e.kdl, g);
  KDL::ChainJntToJacSolver jac(e.kdl);
  KDL::ChainJntToJacDotSolver jacdot(e.kdl);
  const auto un = static_cast<unsigned>(e.n);
  KDL::JntArray q(un), qd(un), qdd(un), zero(un), tau(un);
  q.data = e.q;
  qd.data = e.qd;
  qdd.data = e.qdd;
  const KDL::JntArrayVel qv(q, qd);
  KDL::JntSpaceInertiaMatrix M(un);
  KDL::Jacobian J(un);
  KDL::Twist a;
  KDL::Wrenches f(e.kdl.getNrOfSegments(), KDL::Wrench::Zero());
  Cholesky llt(e.n);
  timed(state, name, [&] {
    switch (piece) {
      case 0:
        rne.CartToJnt(q, qd, qdd, f, tau);
        break;
      case 1:
        dyn.JntToMass(q, M);
        break;
      case 2:
        jac.JntToJac(q, J);
        jacdot.JntToJacDot(qv, a);
        break;
      default:
        dyn.JntToMass(q, M);
        rne.CartToJnt(q, qd, zero, f, tau);
        jac.JntToJac(q, J);
        jacdot.JntToJacDot(qv, a);
        llt.compute(M.data);
        benchmark::DoNotOptimize(llt.matrixLLT().data());
    }
    benchmark::DoNotOptimize(tau.data.data());
    benchmark::DoNotOptimize(M.data.data());
    benchmark::ClobberMemory();
  });
}

void bm_mujoco(benchmark::State& state, const std::string& name, int arm, int piece) {
  Engines& e = engines(arm);
  mjModel* m = e.m;
  mjData* d = e.d;
  Eigen::VectorXd out(e.n);
  Eigen::MatrixXd M(e.n, e.n), jacp(3, e.n), jacr(3, e.n);
  mjtNum acc[6];
  const mjtNum* tip = d->xpos + 3 * e.body;
  const auto jacobians = [&] {
    mj_jac(m, d, jacp.data(), jacr.data(), tip, e.body);
    for (int i = 0; i < e.n; ++i) d->qacc[i] = 0.0;
    mj_rnePostConstraint(m, d);
    mj_objectAcceleration(m, d, mjOBJ_XBODY, e.body, acc, 0);
  };
  timed(state, name, [&] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    switch (piece) {
      case 0:
        for (int i = 0; i < e.n; ++i) d->qacc[i] = e.qdd[i];
        mj_comVel(m, d);
        mj_rne(m, d, 1, out.data());
        break;
      case 1:
        mj_crb(m, d);
        mj_fullM(m, M.data(), d->qM);
        break;
      case 2:
        mj_comVel(m, d);
        jacobians();
        break;
      default:
        mj_crb(m, d);
        mj_factorM(m, d);
        mj_comVel(m, d);
        mj_rne(m, d, 0, out.data());
        jacobians();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(acc);
    benchmark::ClobberMemory();
  });
}

const bool kRegistered = [] {
  for (int arm = 0; arm < 2; ++arm)
    for (int piece = 0; piece < 4; ++piece)
      for (int engine = 0; engine < 3; ++engine) {
        const std::string name =
            std::string("spatial/") + kArms[arm].name + "/" + kPieces[piece] + "/" + kEngines[engine];
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
          if (engine == 0)
            bm_ours(s, name, arm, piece);
          else if (engine == 1)
            bm_kdl(s, name, arm, piece);
          else
            bm_mujoco(s, name, arm, piece);
        })->Unit(benchmark::kNanosecond);
      }
  return true;
}();

}  // namespace
}  // namespace rrb
