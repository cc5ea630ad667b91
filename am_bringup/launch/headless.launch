<launch>
  <!-- Every am_planner nodelet in one manager, no GUI: the base of the tests. -->
  <arg name="manager" default="am_manager"/>
  <arg name="config_dir" default="$(find am_bringup)/config"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="mapping" args="load am_mapping/MappingNodelet $(arg manager)" output="screen" required="true">
    <rosparam command="load" file="$(arg config_dir)/mapping.yaml"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="planning" args="load am_planning/PlanningNodelet $(arg manager)" output="screen" required="true">
    <rosparam command="load" file="$(arg config_dir)/planning.yaml"/>
  </node>
</launch>
