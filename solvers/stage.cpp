#include "solvers/stage.hpp"

namespace rrb {

StageData::StageData(const PlanarChain& chain)
    : q(chain.dof()), qd(chain.dof()), J(2, chain.dof()), M(chain.dof(), chain.dof()), h(chain.dof()) {}

void evaluate_stage(const Problem& p, double t, int piece, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                    ChainWorkspace& ws, StageData& s) {
  s.t = t;
  s.piece = piece;
  s.q = q;
  s.qd = qd;
  s.des = p.path->eval(t, piece);
  jacobian(p.robot, q, ws, s.J, &s.x);
  s.Jdqd = jacobian_dot_times_qd(p.robot, q, qd, ws);
  s.b = s.des.xdd - s.Jdqd;
  mass_matrix(p.robot, q, ws, s.M);
  bias_forces(p.robot, q, qd, ws, s.h);
}

}  // namespace rrb
