<launch>
  <!-- The robot model on the parameter server and the arm on TF: robot_description is the URDF
       generated from config/robot.yaml (+ planning.yaml's joint rate limits) by
       scripts/robot_urdf.py (+ sensor.yaml's camera and lidar mounts), so it always matches the planner's model; robot_state_publisher
       turns the joint states into TF base_link -> ... -> end_effector (the rotor and
       shoulder frames are static). map -> base_link comes from the simulator or, on the
       real robot, from mavros. Included by stack.launch (so by demo, headless and real). -->
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <arg name="joint_state_topic" default="/dynamixel_workbench/joint_states"/>
  <arg name="run_robot_state_publisher" default="true"/>
  <!-- A lab's own URDF (any serial arm, issue 22): the planner, the bridge and the simulator take
       the arm from robot_description, the chain base_link -> end_effector (robot/base_link and
       robot/tip_link name others). Empty: the shipped robot's URDF, generated from robot.yaml. -->
  <arg name="urdf_file" default=""/>

  <param if="$(eval urdf_file == '')" name="robot_description" command="rosrun am_bringup robot_urdf.py $(arg config_dir)/robot.yaml $(arg config_dir)/planning.yaml --sensor $(arg config_dir)/sensor.yaml"/>
  <param unless="$(eval urdf_file == '')" name="robot_description" textfile="$(arg urdf_file)"/>
  <node if="$(arg run_robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher" output="screen" required="true">
    <param name="publish_frequency" value="50.0"/>
    <remap from="joint_states" to="$(arg joint_state_topic)"/>
  </node>
</launch>
