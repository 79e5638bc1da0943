<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lipm_sim</name>
  <version>0.1.0</version>
  <description>MuJoCo simulation of the biped under the node set: 1 kHz joint servo, IMU and foot wrenches in the stabilizer's conventions, ground truth, pushes, ramps; the offline closed loop and its evaluation.</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lipm_common</exec_depend>
  <exec_depend>lipm_stabilizer</exec_depend>
  <exec_depend>lipm_walk_gen</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- the simulator node -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>

  <!-- no rosdep key: mujoco, and example-robot-data (talos_reduced_box.urdf: the stabilizer's
       Talos with boxes under the feet), from pip (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
