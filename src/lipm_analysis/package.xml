<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lipm_analysis</name>
  <version>0.1.0</version>
  <description>Recordings of a walk: rosbag2 reading and writing, the physical checks of a walk, its summary, plots like the paper's and the robot replayed from its joint states (plot_walk).</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lipm_common</exec_depend>
  <exec_depend>lipm_msgs</exec_depend>
  <exec_depend>lipm_walk_gen</exec_depend>
  <exec_depend>lipm_stabilizer</exec_depend>
  <exec_depend>lipm_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>pinocchio</exec_depend>

  <!-- no rosdep key: rosbags and example-robot-data from pip (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
