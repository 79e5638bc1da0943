// lipm_stabilizer._native: the compiled kernels (kernels.hpp).
#include <eigenpy/eigenpy.hpp>

#include "kernels.hpp"

BOOST_PYTHON_MODULE(_native) {
  // pinocchio's converters (Model, Data, SE3) must be registered before ours use them
  boost::python::import("pinocchio");
  eigenpy::enableEigenPy();
  lipm::expose_whole_body_ik();
  lipm::expose_feed_forward();
  lipm::expose_whole_body_tick();
}
