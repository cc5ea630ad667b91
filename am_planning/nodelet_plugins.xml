<library path="lib/libam_planning_nodelets">
  <class name="am_planning/PlanningNodelet" type="am_planning::PlanningNodelet" base_class_type="nodelet::Nodelet">
    <description>Plans coupled multirotor + arm trajectories to end-effector goals on a worker thread.</description>
  </class>
</library>
