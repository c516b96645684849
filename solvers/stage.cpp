#include "solvers/stage.hpp"

namespace rrb {

StageData::StageData(const Problem& p)
    : m(p.task_dim()),
      q(p.robot.dof()),
      qd(p.robot.dof()),
      J(p.task_dim(), p.robot.dof()),
      Jdqd(p.task_dim()),
      b(p.task_dim()),
      M(p.robot.dof(), p.robot.dof()),
      h(p.robot.dof()) {
  des.x.setZero(p.robot.point_dim());
  des.xd.setZero(p.robot.point_dim());
  des.xdd.setZero(p.robot.point_dim());
  x.setZero(p.robot.point_dim());
}

void evaluate_stage(const Problem& p, double t, int piece, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                    RobotWorkspace& ws, StageData& s) {
  s.t = t;
  s.piece = piece;
  s.q = q;
  s.qd = qd;
  s.des = p.path->eval(t, piece);
  if (const PlanarChain* c = p.robot.planar()) {
    Vector2d x, Jdqd;
    planar_stage(*c, q, qd, *ws.planar, x, s.J, Jdqd, s.M, s.h);
    s.x = x;
    s.Jdqd = Jdqd;
  } else {
    SpatialStage& st = *ws.spatial_stage;
    evaluate_stage(*p.robot.spatial(), q, qd, *ws.spatial, st);
    s.x = st.x;
    s.R = st.R;
    s.J = st.J.topRows(s.m);  // position: the linear rows; pose: all six
    s.Jdqd = st.Jdqd.head(s.m);
    s.M = st.M;
    s.h = st.h;
  }
  // b = [x_ddot_des - (J_dot q_dot)_lin ; w_dot_des - (J_dot q_dot)_ang], open loop (eq. 4).
  const int k = static_cast<int>(s.des.xdd.size());
  s.b.head(k) = s.des.xdd - s.Jdqd.head(k);
  if (s.m > k) s.b.tail(3) = s.des.wd - s.Jdqd.tail(3);
}

}  // namespace rrb
