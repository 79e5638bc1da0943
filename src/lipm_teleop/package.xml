<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lipm_teleop</name>
  <version>0.1.0</version>
  <description>Gamepad teleoperation of the walk (Joy to StepCommand), a scripted virtual gamepad (with footstep plans and WalkTo goals) and an SDL2 gamepad bridge.</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>lipm_common</exec_depend>
  <exec_depend>lipm_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- gamepad_bridge: SDL2 game controllers (pip: pygame-ce; the rosdep key installs pygame) -->

  <!-- no rosdep key: pygame-ce (gamepad_bridge only) from pip (requirements.txt) -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
