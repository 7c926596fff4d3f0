<!-- Visual sonar under ROS 1.
       roslaunch vsonar_ros vsonar.launch sim:=true          the whole loop in the simulator
       roslaunch vsonar_ros vsonar.launch config:=/path/robot.yaml image:=/camera/image_raw
     The node reads the CLI's YAML (config), its own parameters (params) and overrides of
     the YAML's keys; see docs/ros.md. -->
<launch>
  <arg name="sim" default="false" doc="run the simulator's robot (sim_node) as the camera and the robot"/>
  <arg name="config" default="$(find vsonar_ros)/config/presets/robocup_aibo.yaml"
       doc="the vsonar config (the same YAML as the CLI's --config)"/>
  <arg name="params" default="$(find vsonar_ros)/config/vsonar_params.yaml"
       doc="the node's ROS parameters"/>
  <arg name="image" default="camera/image_raw" doc="the image topic; camera_info beside it"/>
  <arg name="cmd_vel" default="$(arg sim)" doc="drive with the paper's wander behaviour"/>
  <arg name="nodelet" default="false" doc="run as nodelets in one manager (no copies of images)"/>
  <arg name="rviz" default="false" doc="start rviz with vsonar's view"/>
  <!-- the simulator -->
  <arg name="world" default="" doc="a world file (docs/worlds.md); empty: the paper's arena"/>
  <arg name="seed" default="1"/>
  <arg name="obstacles" default="" doc="random obstacles in the paper's arena; empty: sim_node's default (8)"/>
  <arg name="moving_robots" default="0"/>
  <arg name="mats" default="0" doc="mats of other floor colours in the paper's arena (0-10; not with world)"/>
  <arg name="encoding" default="yuv422_yuy2" doc="the simulated camera's encoding"/>
  <arg name="head_pan_deg" default="" doc="the head's pan amplitude; empty: sim_node's default (45)"/>
  <arg name="render" default="hard" doc="the simulated camera: hard (real light, docs/dataset.md) or plain"/>
  <arg name="train_on_world" default="false"
       doc="train the table on the simulated world itself (else on other scenes, in other light)"/>
  <arg name="sim_time" default="true"
       doc="with sim: all nodes on the simulation's time (/use_sim_time, sim_node publishes /clock)"/>
  <arg name="lockstep" default="$(arg sim_time)"
       doc="with sim: the world waits for the scan of each frame (the sonar sees every frame, however busy the CPU); needs sim_time"/>
  <arg name="rate" default="1.0" doc="with sim: at most this many simulated seconds per second (other than 1: needs sim_time)"/>
  <arg name="table" default="$(optenv ROS_HOME /tmp)/vsonar_sim_$(anon table).tm"
       doc="where the simulator writes the colour table it trains (the node reads it)"/>

  <node if="$(arg nodelet)" pkg="nodelet" type="nodelet" name="vsonar_manager" args="manager"
        output="screen"/>

  <group if="$(arg sim)">
    <param if="$(arg sim_time)" name="/use_sim_time" value="true"/>
    <arg name="sim_launch" value="$(eval 'load vsonar_ros/SimNodelet vsonar_manager' if str(arg('nodelet')).lower() == 'true' else '')"/>
    <node pkg="$(eval 'nodelet' if str(arg('nodelet')).lower() == 'true' else 'vsonar_ros')"
          type="$(eval 'nodelet' if str(arg('nodelet')).lower() == 'true' else 'sim_node')"
          name="vsonar_sim" args="$(arg sim_launch)" output="screen" required="true">
      <param name="config" value="$(arg config)"/>
      <param name="world" value="$(arg world)"/>
      <param name="seed" value="$(arg seed)"/>
      <param if="$(eval arg('obstacles') != '')" name="obstacles" value="$(arg obstacles)"/>
      <param name="moving_robots" value="$(arg moving_robots)"/>
      <param name="mats" value="$(arg mats)"/>
      <param name="encoding" value="$(arg encoding)"/>
      <param if="$(eval arg('head_pan_deg') != '')" name="head_pan_deg" value="$(arg head_pan_deg)"/>
      <param name="table_out" value="$(arg table)"/>
      <param name="render" value="$(arg render)"/>
      <param name="train_on_world" value="$(arg train_on_world)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="rate" value="$(arg rate)"/>
    </node>
  </group>

  <arg name="sonar_launch" value="$(eval 'load vsonar_ros/SonarNodelet vsonar_manager' if str(arg('nodelet')).lower() == 'true' else '')"/>
  <node pkg="$(eval 'nodelet' if str(arg('nodelet')).lower() == 'true' else 'vsonar_ros')"
        type="$(eval 'nodelet' if str(arg('nodelet')).lower() == 'true' else 'vsonar_node')"
        name="vsonar" args="$(arg sonar_launch)" output="screen" required="true">
    <rosparam command="load" file="$(arg params)"/>
    <param name="config" value="$(arg config)"/>
    <param name="publish_cmd_vel" value="$(arg cmd_vel)"/>
    <param if="$(arg sim)" name="colors/table" value="$(arg table)"/>
    <remap from="image" to="$(arg image)"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find vsonar_ros)/rviz/vsonar.rviz"/>
</launch>
