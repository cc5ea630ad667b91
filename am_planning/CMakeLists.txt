cmake_minimum_required(VERSION 3.10)
project(am_planning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(ROS_DEPS roscpp nodelet pluginlib std_msgs std_srvs rosgraph_msgs geometry_msgs sensor_msgs nav_msgs
    visualization_msgs trajectory_msgs interactive_markers tf2 tf2_ros tf2_eigen actionlib actionlib_msgs dynamic_reconfigure am_msgs am_mapping)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(Eigen3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(yaml-cpp REQUIRED)
# The arm chain from a URDF (io/urdf_chain.h): urdfdom and its console_bridge, both ROS-free.
find_package(urdfdom REQUIRED)
find_package(console_bridge REQUIRED)
if(NOT YAML_CPP_LIBRARIES)
  set(YAML_CPP_LIBRARIES yaml-cpp)
endif()
# NLopt 2.6 (Noetic) exports NLopt::nlopt too; fall back to the plain variable otherwise.
if(TARGET NLopt::nlopt)
  set(AM_NLOPT NLopt::nlopt)
else()
  set(AM_NLOPT ${NLOPT_LIBRARIES})
endif()

# Live tuning (issue 21): am_planning/PlanningTuningConfig.h, am_planning/BridgeEnvelopeConfig.h
generate_dynamic_reconfigure_options(cfg/PlanningTuning.cfg cfg/BridgeEnvelope.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES am_planning_model am_planning_trajectory am_planning_safety am_planning_planner am_planning_online am_planning_execution
            am_planning_sim am_planning_io am_planning_ros
  CATKIN_DEPENDS ${ROS_DEPS})

# AM_WARNINGS and the am_add_* helpers come from am_mapping (cmake/am_build.cmake, CFG_EXTRAS).
# am_mapping's ROS-free libraries, found through catkin but linked without any ROS library.
set(AM_MAPPING_CORE_LIBS)
foreach(lib ${am_mapping_LIBRARIES})
  if(lib MATCHES "am_mapping_core|am_mapping_io|octomap|octomath|ompl|yaml")
    list(APPEND AM_MAPPING_CORE_LIBS ${lib})
  endif()
endforeach()

# One library per folder (concern), linked one way only; tools/check_layers.py checks the
# includes against the same order (src/README.md):
#   model <- trajectory <- safety <- planner <- io <- scenes (tools and tests only)
#   planner <- online;  safety <- execution;  model <- sim;  ROS-free layers <- ros <- nodelets/<nodelet>
# ---- ROS-free: Eigen, NLopt, yaml-cpp and am_mapping's core only ----
am_add_library(am_planning_model src/model LIBS Eigen3::Eigen)
am_add_library(am_planning_trajectory src/trajectory LIBS am_planning_model)
am_add_library(am_planning_safety src/safety SYSTEM_INCLUDES ${am_mapping_INCLUDE_DIRS}
  LIBS am_planning_trajectory ${AM_MAPPING_CORE_LIBS})
am_add_library(am_planning_planner src/planner SYSTEM_INCLUDES ${am_mapping_INCLUDE_DIRS}
  LIBS am_planning_safety ${AM_NLOPT} ${AM_MAPPING_CORE_LIBS})
am_add_library(am_planning_execution src/execution LIBS am_planning_safety)
am_add_library(am_planning_sim src/sim SYSTEM_INCLUDES ${am_mapping_INCLUDE_DIRS} LIBS am_planning_model ${AM_MAPPING_CORE_LIBS})
am_add_library(am_planning_online src/online SYSTEM_INCLUDES ${am_mapping_INCLUDE_DIRS} LIBS am_planning_planner)
am_add_library(am_planning_io src/io SYSTEM_INCLUDES ${urdfdom_INCLUDE_DIRS} ${console_bridge_INCLUDE_DIRS}
  LIBS am_planning_planner ${YAML_CPP_LIBRARIES} ${urdfdom_LIBRARIES} ${console_bridge_LIBRARIES})
# Scene generators for benchmarks and tests: never linked by a nodelet.
am_add_library(am_planning_scenes src/scenes LIBS am_planning_io am_planning_planner)

# ---- ROS adapters: shared helpers, then one library per nodelet (nodelet_plugins.xml) ----
am_add_library(am_planning_ros src/ros ROS LIBS am_planning_io am_planning_trajectory am_planning_sim ${catkin_LIBRARIES})
am_add_library(am_planning_planning_nodelet src/nodelets/planning ROS
  LIBS am_planning_ros am_planning_online am_planning_planner ${catkin_LIBRARIES})
am_add_library(am_planning_bridge_nodelet src/nodelets/bridge ROS
  LIBS am_planning_ros am_planning_execution ${catkin_LIBRARIES})
am_add_library(am_planning_sim_nodelet src/nodelets/sim ROS LIBS am_planning_ros am_planning_sim ${catkin_LIBRARIES})
am_add_library(am_planning_goal_marker_nodelet src/nodelets/goal_marker ROS LIBS am_planning_ros ${catkin_LIBRARIES})
am_add_library(am_planning_sensor_nodelet src/nodelets/sensor ROS LIBS am_planning_ros am_planning_sim ${catkin_LIBRARIES})
add_dependencies(am_planning_planning_nodelet ${PROJECT_NAME}_gencfg)
add_dependencies(am_planning_bridge_nodelet ${PROJECT_NAME}_gencfg)
set(AM_PLANNING_NODELETS am_planning_planning_nodelet am_planning_bridge_nodelet am_planning_sim_nodelet
    am_planning_goal_marker_nodelet am_planning_sensor_nodelet)

# ---- Command-line tools and benchmarks (ROS-free): am_plan, am_bench_* ----
am_add_tools(am_planning_scenes am_planning_io am_planning_online am_planning_planner am_planning_execution am_planning_sim)

install(TARGETS am_planning_model am_planning_trajectory am_planning_safety am_planning_planner am_planning_online
        am_planning_execution
        am_planning_sim am_planning_io am_planning_scenes am_planning_ros ${AM_PLANNING_NODELETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  am_add_core_gtests(am_planning am_planning_scenes am_planning_io am_planning_online am_planning_planner am_planning_execution am_planning_sim
    DEFINITIONS AM_PLAN_EXE="${CATKIN_DEVEL_PREFIX}/lib/am_planning/am_plan"
                AM_FLOWN_CONTACT_EXE="${CATKIN_DEVEL_PREFIX}/lib/am_planning/am_flown_contact"
                AM_BENCH_ONLINE_EXE="${CATKIN_DEVEL_PREFIX}/lib/am_planning/am_bench_online")
  # The tests that run a tool build it first (a workspace that builds only the tests, like
  # `make sanitize`, has the tool too).
  foreach(test_and_tool am_plan_regression_test:am_plan flown_contact_tool_test:am_flown_contact
                        bench_online_tool_test:am_bench_online)
    string(REPLACE ":" ";" test_and_tool ${test_and_tool})
    list(GET test_and_tool 0 test_name)
    list(GET test_and_tool 1 tool)
    if(TARGET am_planning_${test_name})
      add_dependencies(am_planning_${test_name} ${tool})
    endif()
  endforeach()
  # ROS-side gtests without roscore (message round trips, wire MD5s): test/ros/*_msgtest.cpp
  file(GLOB AM_PLANNING_MSG_TESTS CONFIGURE_DEPENDS test/ros/*_msgtest.cpp)
  foreach(test_src ${AM_PLANNING_MSG_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    catkin_add_gtest(am_planning_${test_name} ${test_src})
    if(NOT TARGET am_planning_${test_name})
      continue()  # no GTest: catkin_add_gtest() only warned
    endif()
    target_include_directories(am_planning_${test_name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    # Message tests exercise the ROS-side helpers (trajectory conversions, wire-compatible
    # mavros messages) that live in the nodelet library.
    target_link_libraries(am_planning_${test_name} ${AM_PLANNING_NODELETS} am_planning_ros am_planning_io ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
    target_compile_options(am_planning_${test_name} PRIVATE ${AM_WARNINGS})
    # .msg sources for recomputing wire MD5 sums (mavros_msgs: official text kept as test data).
    target_compile_definitions(am_planning_${test_name} PRIVATE
      AM_STD_MSGS_MSG_DIR="${std_msgs_DIR}/../msg"
      AM_GEOMETRY_MSGS_MSG_DIR="${geometry_msgs_DIR}/../msg"
      AM_MAVROS_MSGS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/ros/mavros_msgs")
    add_dependencies(am_planning_${test_name} ${catkin_EXPORTED_TARGETS})
  endforeach()
  # Rostests of the real nodelets: test/*.test, with gtest clients test/ros/*_rostest.cpp.
  find_package(rostest REQUIRED)
  am_add_rostest_clients(am_planning am_planning_ros am_planning_io am_planning_online am_planning_planner am_planning_sim)
  # The URDF check (test/urdf_model.test, run by am_bringup) parses robot_description.
  if(TARGET am_planning_urdf_rostest)
    find_package(urdf REQUIRED)
    target_include_directories(am_planning_urdf_rostest SYSTEM PRIVATE ${urdf_INCLUDE_DIRS})
    target_link_libraries(am_planning_urdf_rostest ${urdf_LIBRARIES})
  endif()
  file(GLOB AM_PLANNING_ROSTESTS CONFIGURE_DEPENDS test/*.test)
  foreach(t ${AM_PLANNING_ROSTESTS})
    add_rostest(${t})
  endforeach()
endif()
