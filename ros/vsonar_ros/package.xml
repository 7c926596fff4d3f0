<?xml version="1.0"?>
<package format="2">
  <name>vsonar_ros</name>
  <version>0.2.0</version>
  <description>
    Visual sonar (Lenser and Veloso) for ROS 1: one colour camera as a sonar-like range sensor
    with memory. Publishes a REP-117 LaserScan of the obstacles around the robot, the radial model
    as markers, a debug overlay and, optionally, the paper's wander behaviour as cmd_vel. Also a
    simulator bridge (sim_node) so the whole stack runs without a robot.
  </description>
  <maintainer email="vsonar@example.org">vsonar developers</maintainer>
  <license>TBD (the project has not chosen one yet)</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>image_transport</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>rosgraph_msgs</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
