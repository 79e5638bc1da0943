// The whole-body part of one stabilizer tick in one call: sole targets, IK, joint rates, the
// whole-body state, feed-forward torques. Exact replacement of Stabilizer._whole_body_plain
// (lipm_stabilizer/stabilizer.py, which defines each step), proven equal by
// tests/stabilizer/test_whole_body_kernel.py; the Python steps' interpreter overhead was most
// of the tick.
#include <pinocchio/algorithm/joint-configuration.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "feed_forward.hpp"
#include "kernels.hpp"
#include "whole_body_ik.hpp"

namespace lipm {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector4d;

// rotation of a quaternion x, y, z, w (Eigen's own order is w first)
Eigen::Matrix3d rotation(const Vector4d &xyzw) {
  return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).toRotationMatrix();
}

std::vector<int> indices(bp::object sequence) {
  std::vector<int> out;
  for (long i = 0, n = bp::len(sequence); i < n; ++i) out.push_back(bp::extract<int>(sequence[i]));
  return out;
}

class WholeBodyTick {
 public:
  WholeBodyTick(bp::object ik, bp::object ff, bp::object reduced, bp::object full,
                bp::object reduced_to_full_q, bp::object reduced_to_full_v,
                const VectorXd &q_ref_full, double mass)
      : ik_ref_(ik), ff_ref_(ff), reduced_ref_(reduced), full_ref_(full),
        ik_(bp::extract<WholeBodyIK &>(ik)()), ff_(bp::extract<FeedForward &>(ff)()),
        reduced_(bp::extract<const Model &>(reduced)()), full_(bp::extract<const Model &>(full)()),
        to_full_q_(indices(reduced_to_full_q)), to_full_v_(indices(reduced_to_full_v)),
        q_ref_(q_ref_full), mass_(mass), gravity_(full_.gravity.linear()) {
    if (q_ref_.size() != full_.nq || static_cast<long>(to_full_q_.size()) != reduced_.nq ||
        static_cast<long>(to_full_v_.size()) != reduced_.nv)
      throw std::invalid_argument("WholeBodyTick: index maps or q_ref mis-sized");
    for (const int i : to_full_q_)
      if (i < 0 || i >= full_.nq) throw std::invalid_argument("WholeBodyTick: bad q index");
    for (const int i : to_full_v_)
      if (i < 0 || i >= full_.nv) throw std::invalid_argument("WholeBodyTick: bad v index");
  }

  // Stabilizer._whole_body_plain's arguments and result, in its order
  bp::tuple tick(const Vector3d &left_position, const Vector4d &left_quaternion,
                 const Vector3d &right_position, const Vector4d &right_quaternion,
                 const Vector3d &zmp, const Vector2d &theta, double weight_left, double weight_right,
                 const Vector3d &com, const Vector4d &base_quaternion,
                 const Vector3d &com_acceleration, int support, double dt, bp::object q_prev,
                 bp::object v_prev, double dt_prev) {
    if (support < 0 || support > 2)  // lipm_common.sides.Support: DOUBLE, LEFT, RIGHT
      throw std::invalid_argument("WholeBodyTick.tick: support must be 0, 1 or 2");
    const long nv = reduced_.nv;
    const bool has_previous = !q_prev.is_none(), has_v_before = !v_prev.is_none();
    const VectorXd previous = has_previous ? bp::extract<VectorXd>(q_prev)() : VectorXd();
    const VectorXd v_before = has_v_before ? bp::extract<VectorXd>(v_prev)() : VectorXd();
    if (has_previous && previous.size() != reduced_.nq)
      throw std::invalid_argument("WholeBodyTick.tick: q_prev is not a configuration");
    if (has_v_before && v_before.size() != nv)
      throw std::invalid_argument("WholeBodyTick.tick: v_prev is not a velocity");
    // sole targets, each rotated about the ZMP by its share of the inclination correction
    const Vector3d positions[2] = {left_position, right_position};
    const Vector4d quaternions[2] = {left_quaternion, right_quaternion};
    const double weights[2] = {weight_left, weight_right};
    const bool tilted = theta[0] != 0.0 || theta[1] != 0.0;
    pinocchio::SE3 feet[2];
    for (int i = 0; i < 2; ++i) {
      feet[i] = pinocchio::SE3(rotation(quaternions[i]), positions[i]);
      if (weights[i] > 0.0 && tilted) {
        const Eigen::Matrix3d tilt =
            pinocchio::exp3(Vector3d(theta[0], theta[1], 0.0) * weights[i]);
        feet[i] = pinocchio::SE3(tilt, zmp) *
                  pinocchio::SE3(feet[i].rotation(), Vector3d(positions[i] - zmp));
      }
    }
    const Eigen::Matrix3d base_rotation = rotation(base_quaternion);
    const auto ik_start = std::chrono::steady_clock::now();
    const IKSolution ik = ik_.solve(feet[0], feet[1], com, base_rotation, dt);
    const std::chrono::duration<double> ik_time = std::chrono::steady_clock::now() - ik_start;

    // joint rates: backward differences of the published postures
    VectorXd v = VectorXd::Zero(nv), a = VectorXd::Zero(nv);
    if (has_previous) {
      v = pinocchio::difference(reduced_, previous, ik.q) / dt;
      if (has_v_before) a = (v - v_before) / (0.5 * (dt + dt_prev));
    }
    // the whole body: other joints at the reference posture, at rest
    VectorXd q_full = q_ref_, v_full = VectorXd::Zero(full_.nv), a_full = v_full;
    for (long i = 0; i < reduced_.nq; ++i) q_full[to_full_q_[i]] = ik.q[i];
    for (long i = 0; i < nv; ++i) {
      v_full[to_full_v_[i]] = v[i];
      a_full[to_full_v_[i]] = a[i];
    }

    // feed-forward: the plan's total contact force at the ZMP, split by load share
    const Vector3d force = mass_ * (com_acceleration - gravity_);
    const auto [left, right] = ff_.kinematics(q_full);
    double share[2] = {1.0, 0.0};  // single support on the left
    if (support == 2) {
      share[0] = 0.0, share[1] = 1.0;
    } else if (support == 0) {
      const double rx = right[0], ry = right[1], ax = left[0] - rx, ay = left[1] - ry;
      const double length2 = ax * ax + ay * ay;
      share[0] = length2 < 1e-12
                     ? 0.5
                     : std::min(std::max(((zmp[0] - rx) * ax + (zmp[1] - ry) * ay) / length2,
                                         0.0), 1.0);
      share[1] = 1.0 - share[0];
    }
    const Vector3d offset = zmp - (share[0] * left + share[1] * right);
    Vector6 whole;
    whole << force, offset.cross(force);
    const Torques ff =
        ff_.torques(v_full, a_full, share[0], share[1], share[0] * whole, share[1] * whole);

    const bool finite = q_full.allFinite() && v.allFinite() && a.allFinite() && ff.tau.allFinite();
    const double floor = std::min(feet[0].translation()[2], feet[1].translation()[2]);
    const VectorXd joints_q = q_full.tail(full_.nq - 7), joints_v = v_full.tail(full_.nv - 6);
    const Vector3d base_position = q_full.head<3>();
    const Vector4d base_orientation = q_full.segment<4>(3);
    const Vector6 base_velocity = v_full.head<6>();
    bp::list result;
    for (const bp::object &item :
         {bp::object(ik.q), bp::object(v), bp::object(joints_q), bp::object(joints_v),
          bp::object(ff.tau), bp::object(base_position), bp::object(base_orientation),
          bp::object(base_velocity), bp::object(floor), bp::object(finite),
          bp::object(ik.foot_position_error), bp::object(ik.foot_orientation_error),
          bp::object(ik.com_error), bp::object(ik.base_orientation_error),
          bp::object(ik.iterations), bp::object(ik.limit_hits), bp::object(ik.velocity_limited),
          bp::object(ik.unreachable), bp::object(ff.wrench_left), bp::object(ff.wrench_right),
          bp::object(ff.worst_effort_ratio), bp::object(ff.effort_clipped),
          bp::object(ff.base_residual), bp::object(ik_time.count())})
      result.append(item);
    return bp::tuple(result);
  }

 private:
  bp::object ik_ref_, ff_ref_, reduced_ref_, full_ref_;
  WholeBodyIK &ik_;
  FeedForward &ff_;
  const Model &reduced_, &full_;
  std::vector<int> to_full_q_, to_full_v_;
  VectorXd q_ref_;
  double mass_;
  Vector3d gravity_;
};

}  // namespace

void expose_whole_body_tick() {
  bp::class_<WholeBodyTick, boost::noncopyable>(
      "WholeBodyTick",
      "Sole targets, IK, joint rates and feed-forward torques of one tick in one call.",
      bp::init<bp::object, bp::object, bp::object, bp::object, bp::object, bp::object,
               const VectorXd &, double>(
          bp::args("self", "ik", "feed_forward", "reduced", "full", "reduced_to_full_q",
                   "reduced_to_full_v", "q_ref_full", "mass")))
      .def("tick", &WholeBodyTick::tick,
           bp::args("self", "left_position", "left_quaternion", "right_position",
                    "right_quaternion", "zmp", "theta", "weight_left", "weight_right", "com", "base_quaternion",
                    "com_acceleration", "support", "dt", "q_prev", "v_prev", "dt_prev"),
           "the fields of lipm_stabilizer.stabilizer.WholeBody, in order");
}

}  // namespace lipm
