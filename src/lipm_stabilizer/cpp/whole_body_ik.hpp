// One tick of the whole-body IK (lipm_stabilizer/ik.py explains the method): a weighted
// Levenberg-Marquardt step on 18 task rows, box-constrained by the URDF position limits and
// the per-tick motion bound, warm-started from the previous tick moved on at its velocity.
#pragma once

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "kernels.hpp"

namespace lipm {

using Eigen::VectorXd;

inline constexpr double kAtLimit = 1e-9;  // a joint this close to a URDF limit counts as a limit hit

// H x = g for symmetric positive definite H; a zero step if H is not (numerically) SPD
inline VectorXd spd_solve(const Eigen::MatrixXd &H, const VectorXd &g) {
  Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) return VectorXd::Zero(g.size());
  return llt.solve(g);
}

// one tick's result (the Python tuple of WholeBodyIK.solve, in its order)
struct IKSolution {
  VectorXd q;
  double foot_position_error, foot_orientation_error, com_error, base_orientation_error;
  int iterations;
  long limit_hits;
  bool velocity_limited, unreachable;
};

class WholeBodyIK {
 public:
  WholeBodyIK(bp::object model, bp::object data, pinocchio::FrameIndex left,
              pinocchio::FrameIndex right, const VectorXd &q_ref, const VectorXd &velocity_limit,
              const VectorXd &weights, double damping, double tolerance,
              double unreachable_threshold, int max_iterations, int initial_iterations)
      : b_(model, data), lf_(left), rf_(right), q_ref_(q_ref), vmax_(velocity_limit),
        w_(weights), damping_(damping), tolerance_(tolerance),
        unreachable_(unreachable_threshold), max_iterations_(max_iterations),
        initial_iterations_(initial_iterations) {
    const Model &m = b_.m;
    nv_ = static_cast<int>(m.nv);
    nj_ = nv_ - 6;
    // q[7:] and v[6:] are the same joints: a free flyer, then one coordinate per leg DoF
    if (m.nq != m.nv + 1)
      throw std::invalid_argument("WholeBodyIK: a free flyer and 1-DoF leg joints only");
    if (w_.size() != 18 || vmax_.size() != nv_ || q_ref_.size() != m.nq)
      throw std::invalid_argument("WholeBodyIK: weights, velocity limits or q_ref mis-sized");
    if (lf_ >= m.frames.size() || rf_ >= m.frames.size())
      throw std::invalid_argument("WholeBodyIK: no such foot frame in the model");
    qmin_ = m.lowerPositionLimit.tail(nj_);
    qmax_ = m.upperPositionLimit.tail(nj_);
    J_.setZero(18, nv_);
    J_.block<3, 3>(15, 3).setIdentity();  // base angular velocity is v[3:6], LOCAL
    J6_.setZero(6, nv_);
    e_.setZero(18);
    moved_.setZero(nv_);
  }

  // one tick: targets for both soles, the CoM (world) and the base orientation
  IKSolution solve(const pinocchio::SE3 &left, const pinocchio::SE3 &right,
                   const Eigen::Vector3d &com, const Eigen::Matrix3d &base_rotation, double dt) {
    const Model &m = b_.m;
    const double inf = std::numeric_limits<double>::infinity();
    VectorXd bound, q;
    int iterations;
    if (!has_q_) {  // nothing solved yet: from the reference posture, no motion bound
      bound.setConstant(nv_, inf);
      moved_.setZero();
      q = q_ref_;
      iterations = initial_iterations_;
    } else {  // warm start: the previous solution moved on at its last velocity
      bound = vmax_ * dt;
      moved_ = moved_.cwiseMax(-bound).cwiseMin(bound);
      const VectorXd start_joints = q_.tail(nj_);
      moved_.tail(nj_) =
          (start_joints + moved_.tail(nj_)).cwiseMax(qmin_).cwiseMin(qmax_) - start_joints;
      q.resize(m.nq);
      pinocchio::integrate(m, q_, moved_, q);
      iterations = max_iterations_;
    }
    bool velocity_limited = false;
    int done = 0;
    VectorXd lo(nv_), hi(nv_), dq(nv_), next(m.nq);
    for (;; ++done) {
      errors(q, left, right, com, base_rotation);
      if (done == iterations || e_.cwiseAbs().maxCoeff() < tolerance_) break;
      jacobians();
      lo = -bound - moved_;
      hi = bound - moved_;
      lo.tail(nj_) = lo.tail(nj_).cwiseMax(qmin_ - q.tail(nj_));
      hi.tail(nj_) = hi.tail(nj_).cwiseMin(qmax_ - q.tail(nj_));
      hi = hi.cwiseMax(lo);  // empty box (float noise): stay put
      const bool clamped = step(lo, hi, dq);
      moved_ += dq;
      pinocchio::integrate(m, q, dq, next);
      q.swap(next);
      if (clamped) {  // land exactly on the limits despite rounding
        q.tail(nj_) = q.tail(nj_).cwiseMax(qmin_).cwiseMin(qmax_);
        velocity_limited |= (moved_.cwiseAbs().array() >= bound.array() - 1e-12).any();
      }
    }
    double norms[6];  // left position, left rotation, right position, right rotation, CoM, base
    for (int k = 0; k < 6; ++k) norms[k] = e_.segment<3>(3 * k).norm();
    const auto joints = q.tail(nj_).array();
    const long hits = ((joints - qmin_.array()) < kAtLimit).count() +
                      ((qmax_.array() - joints) < kAtLimit).count();
    q_ = q;
    has_q_ = true;
    return {q,        std::max(norms[0], norms[2]), std::max(norms[1], norms[3]),
            norms[4], norms[5], done, hits, velocity_limited,
            *std::max_element(norms, norms + 6) > unreachable_};
  }

  // solve() as the Python tuple
  bp::tuple solve_tuple(const pinocchio::SE3 &left, const pinocchio::SE3 &right,
                        const Eigen::Vector3d &com, const Eigen::Matrix3d &base_rotation,
                        double dt) {
    const IKSolution s = solve(left, right, com, base_rotation, dt);
    return bp::make_tuple(s.q, s.foot_position_error, s.foot_orientation_error, s.com_error,
                          s.base_orientation_error, s.iterations, s.limit_hits,
                          s.velocity_limited, s.unreachable);
  }

  // carry on from q at rest: the next solve starts there with no motion of its own
  void hold(const VectorXd &q) {
    if (q.size() != b_.m.nq || !q.allFinite())
      throw std::invalid_argument("WholeBodyIK.hold: a finite configuration of the model");
    q_ = q;
    moved_.setZero();
    has_q_ = true;
  }

 private:
  // kinematics and task errors at q: log6(M^-1 M*) of each sole (LOCAL), CoM (world),
  // log3(R' R*) of the base (LOCAL)
  void errors(const VectorXd &q, const pinocchio::SE3 &left, const pinocchio::SE3 &right,
              const Eigen::Vector3d &com, const Eigen::Matrix3d &base_rotation) {
    const Model &m = b_.m;
    Data &d = b_.d;
    pinocchio::forwardKinematics(m, d, q);
    e_.segment<6>(0) = pinocchio::log6(pinocchio::updateFramePlacement(m, d, lf_).actInv(left))
                           .toVector();
    e_.segment<6>(6) = pinocchio::log6(pinocchio::updateFramePlacement(m, d, rf_).actInv(right))
                           .toVector();
    e_.segment<3>(12) = com - pinocchio::centerOfMass(m, d, pinocchio::POSITION, false);
    e_.segment<3>(15) = pinocchio::log3(d.oMi[1].rotation().transpose() * base_rotation);
  }

  // task Jacobians at the configuration of the last errors()
  void jacobians() {
    const Model &m = b_.m;
    Data &d = b_.d;
    pinocchio::computeJointJacobians(m, d);
    J_.middleRows<3>(12) = pinocchio::jacobianCenterOfMass(m, d, false);
    for (const auto &[row, frame] : {std::pair{0, lf_}, std::pair{6, rf_}}) {
      J6_.setZero();
      pinocchio::getFrameJacobian(m, d, frame, pinocchio::LOCAL, J6_);
      J_.middleRows<6>(row) = J6_;
    }
  }

  // box-constrained weighted LM step (Sugihara's damping e'We + damping): clamp the
  // violators and re-solve the rest; true if any component was clamped
  bool step(const VectorXd &lo, const VectorXd &hi, VectorXd &dq) {
    const Eigen::MatrixXd JtW = J_.transpose() * w_.asDiagonal();
    Eigen::MatrixXd H = JtW * J_;
    H.diagonal().array() += e_.dot(w_.cwiseProduct(e_)) + damping_;
    const VectorXd g = JtW * e_;
    dq = spd_solve(H, g);
    auto outside = [&](int i) { return dq[i] < lo[i] || dq[i] > hi[i]; };
    std::vector<bool> free(nv_, true);
    bool any_out = false;
    for (int i = 0; i < nv_; ++i) any_out |= outside(i);
    if (!any_out) return false;
    for (int round = 0; round < nv_; ++round) {
      bool newly_fixed = false;
      for (int i = 0; i < nv_; ++i) {
        if (free[i] && outside(i)) free[i] = false, newly_fixed = true;
      }
      if (!newly_fixed) break;
      std::vector<int> F, X;
      for (int i = 0; i < nv_; ++i) (free[i] ? F : X).push_back(i);
      for (int i : X) dq[i] = std::min(std::max(dq[i], lo[i]), hi[i]);
      if (!F.empty()) {
        const VectorXd rhs = g(F) - H(F, X) * dq(X);
        dq(F) = spd_solve(H(F, F), rhs);
      }
    }
    dq = dq.cwiseMax(lo).cwiseMin(hi);
    return true;
  }

  Bodies b_;
  pinocchio::FrameIndex lf_, rf_;
  VectorXd q_ref_, vmax_, w_, qmin_, qmax_;
  double damping_, tolerance_, unreachable_;
  int max_iterations_, initial_iterations_, nv_, nj_;
  Eigen::MatrixXd J_;
  pinocchio::Data::Matrix6x J6_;
  VectorXd e_;
  VectorXd q_;          // the last solution
  bool has_q_ = false;
  VectorXd moved_;      // tangent-space motion of the last tick, then of this one
};

}  // namespace lipm
