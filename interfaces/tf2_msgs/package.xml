<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- The pip-only set-up's stand-in for ROS 2 Jazzy's tf2_msgs (geometry2 0.36.4), which PyPI
     does not carry: only TFMessage, the type of /tf and /tf_static, with the upstream
     definition unchanged, so its type hash and wire format are those of a ROS install and a
     real RViz reads our /tf. scripts/setup.sh builds it only when no tf2_msgs is installed;
     tests/test_tf2_msgs.py compares it with an installed tf2_msgs where there is one. -->
<package format="3">
  <name>tf2_msgs</name>
  <version>0.36.4</version>
  <description>TFMessage of ROS 2 Jazzy's tf2_msgs, for a set-up without ROS 2's own.</description>
  <maintainer email="lipm-walk@example.com">lipm walk team</maintainer>
  <license>BSD</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
