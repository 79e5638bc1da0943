// The Pinocchio part of the feed-forward torques (lipm_stabilizer/feedforward.py explains the
// method): tau = RNEA(q, v, a) - sum_i J_i' w_i, with the contact wrenches w_i corrected so that
// the six floating-base rows vanish. The split of the planned wrench between the feet comes
// between kinematics() and torques() (whole_body_tick.cpp; feedforward.py defines it).
#pragma once

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <Eigen/LU>
#include <stdexcept>
#include <utility>

#include "kernels.hpp"

namespace lipm {

using Eigen::VectorXd;

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// A x = b by LU with partial pivoting; a free flyer's base Jacobian is never singular
inline Vector6 solve6(const Matrix6 &A, const Vector6 &b) {
  const Eigen::PartialPivLU<Matrix6> lu(A);
  if (lu.determinant() == 0.0) throw std::runtime_error("singular base Jacobian");
  return lu.solve(b);
}

// torques() of the C++ side, in the order of the Python tuple
struct Torques {
  VectorXd tau;
  Vector6 wrench_left, wrench_right;
  double worst_effort_ratio;
  long effort_clipped;
  double base_residual;
};

class FeedForward {
 public:
  // effort_limit: per actuated joint (the URDF's; Pinocchio 3 and 4 name it differently)
  FeedForward(bp::object model, bp::object data, pinocchio::FrameIndex left,
              pinocchio::FrameIndex right, const VectorXd &effort_limit)
      : b_(model, data), frames_{left, right}, limits_(effort_limit) {
    const Model &m = b_.m;
    if (limits_.size() != m.nv - 6)
      throw std::invalid_argument("FeedForward: one effort limit per actuated joint");
    if (left >= m.frames.size() || right >= m.frames.size())
      throw std::invalid_argument("FeedForward: no such foot frame in the model");
    for (auto &J : J_) J.setZero(6, m.nv);
  }

  // joint Jacobians (and placements) at q; the two sole origins in the world
  std::pair<Eigen::Vector3d, Eigen::Vector3d> kinematics(const VectorXd &q) {
    q_ = q;
    pinocchio::computeJointJacobians(b_.m, b_.d, q_);
    return {pinocchio::updateFramePlacement(b_.m, b_.d, frames_[0]).translation(),
            pinocchio::updateFramePlacement(b_.m, b_.d, frames_[1]).translation()};
  }

  // kinematics() as the Python tuple
  bp::tuple kinematics_tuple(const VectorXd &q) {
    const auto [left, right] = kinematics(q);
    return bp::make_tuple(left, right);
  }

  // torques at the q of the last kinematics() for the first-guess wrenches w (force, moment
  // at the sole origin, world axes) shared by load share s:
  // (tau clipped to the effort limits, corrected w_left, w_right, worst |tau|/limit,
  //  joints clipped, |base rows of the first guess|)
  Torques torques(const VectorXd &v, const VectorXd &a, double share_left, double share_right,
                  const Vector6 &wrench_left, const Vector6 &wrench_right) {
    const Model &m = b_.m;
    Data &d = b_.d;
    VectorXd tau = pinocchio::rnea(m, d, q_, v, a);
    const double s[2] = {share_left, share_right};
    Vector6 w[2] = {wrench_left, wrench_right};
    for (int i = 0; i < 2; ++i) {
      J_[i].setZero();
      pinocchio::getFrameJacobian(m, d, frames_[i], pinocchio::LOCAL_WORLD_ALIGNED, J_[i]);
      tau.noalias() -= J_[i].transpose() * w[i];
    }
    const Vector6 base = tau.head<6>();
    const double residual = base.norm();
    // base rows: sum_i B_i' (s_i dw_i) = tau_base, least norm in dw with B_i = J_i,base
    // (6 x 6, invertible for a free flyer): s_i dw_i = s_i^2 B_i y,
    // (sum_i s_i^2 B_i' B_i) y = tau_base; one loaded foot: B' dw = tau_base
    Vector6 dw[2] = {Vector6::Zero(), Vector6::Zero()};
    if (s[0] > 0.0 && s[1] > 0.0) {
      Matrix6 normal = Matrix6::Zero();
      for (int i = 0; i < 2; ++i) {
        const Matrix6 B = J_[i].leftCols<6>();
        normal += s[i] * s[i] * (B.transpose() * B);
      }
      const Vector6 y = solve6(normal, base);
      for (int i = 0; i < 2; ++i) dw[i] = s[i] * s[i] * (J_[i].leftCols<6>() * y);
    } else {
      const int i = s[0] > 0.0 ? 0 : 1;
      dw[i] = solve6(J_[i].leftCols<6>().transpose(), base);
    }
    for (int i = 0; i < 2; ++i) {
      w[i] += dw[i];
      tau.noalias() -= J_[i].transpose() * dw[i];
    }
    const VectorXd joints = tau.tail(m.nv - 6);
    const Eigen::ArrayXd ratio = joints.array().abs() / limits_.array();
    const VectorXd clipped = joints.cwiseMax(-limits_).cwiseMin(limits_);
    return {clipped, w[0], w[1], ratio.maxCoeff(), (ratio > 1.0).count(), residual};
  }

  // torques() as the Python tuple
  bp::tuple torques_tuple(const VectorXd &v, const VectorXd &a, double share_left,
                          double share_right, const Vector6 &wrench_left,
                          const Vector6 &wrench_right) {
    const Torques t = torques(v, a, share_left, share_right, wrench_left, wrench_right);
    return bp::make_tuple(t.tau, t.wrench_left, t.wrench_right, t.worst_effort_ratio,
                          t.effort_clipped, t.base_residual);
  }

 private:
  Bodies b_;
  pinocchio::FrameIndex frames_[2];
  VectorXd limits_, q_;  // q_: of the last kinematics()
  pinocchio::Data::Matrix6x J_[2];
};

}  // namespace lipm
