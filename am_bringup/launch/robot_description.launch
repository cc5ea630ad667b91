<launch>
  <!-- The robot model on the parameter server and the arm on TF: robot_description is the URDF
       (config/robot.urdf, or urdf_file) with sensor.yaml's camera and lidar mounts added by
       scripts/robot_urdf.py; the planner, the bridge and the simulator read their arm from it, so
       it is the model RViz shows and robot_state_publisher
       turns the joint states into TF base_link -> ... -> end_effector (the rotor and
       shoulder frames are static). map -> base_link comes from the simulator or, on the
       real robot, from mavros. Included by stack.launch (so by demo, headless and real). -->
  <arg name="config_dir" default="$(find am_bringup)/config"/>
  <arg name="joint_state_topic" default="/dynamixel_workbench/joint_states"/>
  <arg name="run_robot_state_publisher" default="true"/>
  <!-- A lab's own URDF (any serial arm, issue 22): the planner, the bridge and the simulator take
       the arm from robot_description, the chain base_link -> end_effector (robot/base_link and
       robot/tip_link name others). Empty: the shipped robot, config/robot.urdf. -->
  <arg name="urdf_file" default=""/>
  <arg name="urdf" value="$(eval arg('urdf_file') if arg('urdf_file') else arg('config_dir') + '/robot.urdf')"/>

  <param name="robot_description" command="rosrun am_bringup robot_urdf.py $(arg urdf) --sensor $(arg config_dir)/sensor.yaml"/>
  <node if="$(arg run_robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher" output="screen" required="true">
    <param name="publish_frequency" value="50.0"/>
    <remap from="joint_states" to="$(arg joint_state_topic)"/>
  </node>
</launch>
