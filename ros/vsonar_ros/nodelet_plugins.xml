<library path="vsonar_ros_nodelets">
  <class name="vsonar_ros/SonarNodelet" type="vsonar_ros::SonarNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Visual sonar: camera image to a REP-117 LaserScan, markers, cmd_vel.</description>
  </class>
  <class name="vsonar_ros/SimNodelet" type="vsonar_ros::SimNodelet"
         base_class_type="nodelet::Nodelet">
    <description>The vsonar simulator's robot: camera, camera_info, tf and odometry.</description>
  </class>
</library>
