// The Python binding of the whole-body IK (whole_body_ik.hpp).
#include "whole_body_ik.hpp"

namespace lipm {

void expose_whole_body_ik() {
  bp::class_<WholeBodyIK, boost::noncopyable>(
      "WholeBodyIK",
      "Warm-started per-tick whole-body IK on a (reduced) pinocchio Model and its Data.",
      bp::init<bp::object, bp::object, pinocchio::FrameIndex, pinocchio::FrameIndex,
               const VectorXd &, const VectorXd &, const VectorXd &, double, double, double,
               int, int>(
          bp::args("self", "model", "data", "left_frame", "right_frame", "q_ref",
                   "velocity_limit", "weights", "damping", "tolerance",
                   "unreachable_threshold", "max_iterations", "initial_iterations")))
      .def("solve", &WholeBodyIK::solve_tuple,
           bp::args("self", "left", "right", "com", "base_rotation", "dt"),
           "(q, foot_position_error, foot_orientation_error, com_error, "
           "base_orientation_error, iterations, limit_hits, velocity_limited, unreachable)")
      .def("hold", &WholeBodyIK::hold, bp::args("self", "q"),
           "carry on from q at rest: the next solve starts there, without motion of its own");
}

}  // namespace lipm
