cmake_minimum_required(VERSION 3.10)
project(am_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)

add_message_files(FILES
  Polyhedron.msg Corridor.msg CoupledTrajectory.msg PlanStats.msg PlanResult.msg EeGoal.msg
  CommittedTrajectory.msg SensorStatus.msg MapSnapshot.msg Envelope.msg TuningStatus.msg)
add_service_files(FILES PlanToEePose.srv ComputeCorridor.srv SaveMap.srv AddBoxes.srv)
add_action_files(FILES ExecuteEeGoal.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
