// The stabilizer's compiled kernels: the per-tick Pinocchio work, written in C++ so that a
// 200 Hz tick is not spent in the interpreter.
// Each kernel works on a pinocchio.Model and pinocchio.Data owned by the Python side, so
// Python code keeps reading the same Data (frame placements) after a call.
#pragma once

#if __has_include(<pinocchio/multibody.hpp>)  // Pinocchio 4
#include <pinocchio/multibody.hpp>
#include <pinocchio/spatial.hpp>
#else  // Pinocchio 3
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <pinocchio/spatial/explog.hpp>
#include <pinocchio/spatial/se3.hpp>
#endif

#include <boost/python.hpp>

namespace lipm {

namespace bp = boost::python;
using Model = pinocchio::Model;
using Data = pinocchio::Data;

// A Model and a Data of the Python side, kept alive as long as the kernel.
struct Bodies {
  Bodies(bp::object model, bp::object data)
      : model_ref(model), data_ref(data), m(bp::extract<const Model &>(model)()),
        d(bp::extract<Data &>(data)()) {}
  bp::object model_ref, data_ref;
  const Model &m;
  Data &d;
};

void expose_whole_body_ik();
void expose_feed_forward();
void expose_whole_body_tick();

}  // namespace lipm
