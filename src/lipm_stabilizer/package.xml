<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lipm_stabilizer</name>
  <version>0.1.0</version>
  <description>Stabilizer: body-inclination and ZMP feedback, Pinocchio whole-body IK and feed-forward torques, published as JointState.</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>ament_cmake_python</buildtool_depend>

  <!-- the compiled kernels (cpp/): built against Pinocchio's C++ API through the CMake targets
       of pinocchio, eigenpy and Boost.Python -->
  <build_depend>pinocchio</build_depend>
  <build_depend>eigenpy</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>libboost-python-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <build_depend>python3-numpy</build_depend>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>lipm_common</exec_depend>
  <exec_depend>lipm_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>pinocchio</exec_depend>

  <!-- no rosdep key: example-robot-data (Talos) from pip (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
