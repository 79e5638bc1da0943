<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lipm_bringup</name>
  <version>0.1.0</version>
  <description>The walk's node graph (config/walk_graph.yaml), its launch file and RViz configuration, and walk_demo: the gamepad experiment through the whole graph, recorded and drawn.</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>lipm_common</exec_depend>
  <exec_depend>lipm_msgs</exec_depend>
  <exec_depend>lipm_walk_gen</exec_depend>
  <exec_depend>lipm_teleop</exec_depend>
  <exec_depend>lipm_stabilizer</exec_depend>
  <exec_depend>lipm_sim</exec_depend>
  <exec_depend>lipm_analysis</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- the launch file, and what it starts beside the walk's nodes (each only where installed) -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>joy</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz2</exec_depend>

  <!-- no rosdep key: example-robot-data (Talos's URDF for robot_state_publisher) from pip (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>launch_testing</test_depend>
  <test_depend>launch_testing_ros</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
