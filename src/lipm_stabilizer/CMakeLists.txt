# lipm_stabilizer: the Python package lipm_stabilizer (ament_cmake_python) and its compiled
# kernels lipm_stabilizer._native (cpp/: whole-body IK and feed-forward on Pinocchio's C++ API,
# a Boost.Python module), built against the exported CMake targets of Pinocchio, eigenpy and
# Boost.Python, which carry their own include directories and compile definitions.
#
# The packages are found on CMAKE_PREFIX_PATH: a ROS 2 install (ros-jazzy-pinocchio and its
# eigenpy, the system's Boost.Python and Eigen) or pip's cmeel prefix (`python -m cmeel cmake`,
# which scripts/env.sh adds). Pass -DPython3_EXECUTABLE=... to build for another interpreter.
cmake_minimum_required(VERSION 3.18)  # FindPython's Development.Module
project(lipm_stabilizer CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release unless told)" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Before ament_cmake (which finds only the interpreter), so that one interpreter is used throughout.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)
find_package(Boost REQUIRED COMPONENTS python${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR})
# eigenpy's and Pinocchio's configs look Boost up again through CMake's FindBoost module, which
# only warns that it does not know Boost versions newer than itself (pip's cmeel-boost).
set(Boost_NO_WARN_NEW_VERSIONS ON)
find_package(eigenpy REQUIRED)
find_package(pinocchio REQUIRED)

# The kernels take pinocchio.Model and Data objects from the pinocchio Python module: they must
# be compiled against the same Pinocchio, or those objects do not convert (or worse).
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c "import pinocchio; print(pinocchio.__version__)"
  OUTPUT_VARIABLE _python_pinocchio_version OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _python_pinocchio_result ERROR_QUIET)
if(NOT _python_pinocchio_result EQUAL 0)
  message(FATAL_ERROR "${Python3_EXECUTABLE} cannot import pinocchio: the kernels need its "
    "Python module at run time (ROS: ros-jazzy-pinocchio; pip: pin)")
elseif(NOT _python_pinocchio_version VERSION_EQUAL pinocchio_VERSION)
  message(FATAL_ERROR "the pinocchio Python module of ${Python3_EXECUTABLE} is "
    "${_python_pinocchio_version}, but CMake found Pinocchio ${pinocchio_VERSION} in "
    "${pinocchio_DIR}: put the prefix of the same installation first on CMAKE_PREFIX_PATH "
    "(pip: `python -m cmeel cmake`)")
endif()
message(STATUS "lipm_stabilizer: Pinocchio ${pinocchio_VERSION} (${pinocchio_DIR}), "
  "eigenpy ${eigenpy_VERSION}, Boost ${Boost_VERSION}, Python ${Python3_VERSION}")

ament_get_python_install_dir(_python_install_dir)

# The extension module lipm_stabilizer._native. The dependencies' include directories come from
# imported targets, hence are SYSTEM: their headers' warnings are not ours.
Python3_add_library(_native MODULE WITH_SOABI
  cpp/module.cpp cpp/whole_body_ik.cpp cpp/feed_forward.cpp cpp/whole_body_tick.cpp)
target_link_libraries(_native PRIVATE
  pinocchio::pinocchio
  eigenpy::eigenpy
  Boost::python${Python3_VERSION_MAJOR}${Python3_VERSION_MINOR}
  Python3::NumPy)
target_compile_options(_native PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O2>)
# WholeBodyTick.tick takes 16 arguments besides self, Boost.Python's default limit
target_compile_definitions(_native PRIVATE BOOST_PYTHON_MAX_ARITY=20)
# Find the libraries of a prefix off the loader's paths (pip's cmeel prefix) at run time.
set_target_properties(_native PROPERTIES INSTALL_RPATH_USE_LINK_PATH TRUE)
install(TARGETS _native LIBRARY DESTINATION "${_python_install_dir}/${PROJECT_NAME}")

# The Python package, and its console script (setup.cfg's entry point) as lib/<pkg>/stabilizer,
# where `ros2 run lipm_stabilizer stabilizer` looks.
ament_python_install_package(${PROJECT_NAME} SCRIPTS_DESTINATION lib/${PROJECT_NAME})

install(DIRECTORY config DESTINATION share/${PROJECT_NAME})

ament_package()
