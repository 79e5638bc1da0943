// The Python binding of the feed-forward torques (feed_forward.hpp).
#include "feed_forward.hpp"

namespace lipm {

void expose_feed_forward() {
  bp::class_<FeedForward, boost::noncopyable>(
      "FeedForward", "Inverse dynamics with contact wrenches on a pinocchio Model and its Data.",
      bp::init<bp::object, bp::object, pinocchio::FrameIndex, pinocchio::FrameIndex,
               const VectorXd &>(
          bp::args("self", "model", "data", "left_frame", "right_frame", "effort_limit")))
      .def("kinematics", &FeedForward::kinematics_tuple, bp::args("self", "q"),
           "(left sole origin, right sole origin) after the joint Jacobians at q")
      .def("torques", &FeedForward::torques_tuple,
           bp::args("self", "v", "a", "share_left", "share_right", "wrench_left",
                    "wrench_right"),
           "(tau, wrench_left, wrench_right, worst_effort_ratio, effort_clipped, "
           "base_residual)");
}

}  // namespace lipm
