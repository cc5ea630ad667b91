cmake_minimum_required(VERSION 3.10)
project(am_mapping)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(ROS_DEPS roscpp nodelet pluginlib std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs
    visualization_msgs tf2 tf2_ros tf2_eigen tf2_sensor_msgs am_msgs)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
if(NOT YAML_CPP_LIBRARIES)
  set(YAML_CPP_LIBRARIES yaml-cpp)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES am_mapping_core am_mapping_io am_mapping_ros
  CATKIN_DEPENDS ${ROS_DEPS}
  DEPENDS OCTOMAP
  CFG_EXTRAS am_build.cmake)

# The shared build helpers (AM_WARNINGS, am_add_tools, am_add_*_gtests, ...), also exported.
include(cmake/am_build.cmake)

# ---- ROS-free core: Eigen + OctoMap + OMPL only ----
am_add_library(am_mapping_core src/core SYSTEM_INCLUDES ${OCTOMAP_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS}
  LIBS Eigen3::Eigen ${OCTOMAP_LIBRARIES} ${OMPL_LIBRARIES})

# ---- ROS-free file I/O: scenario map sections (yaml-cpp) ----
am_add_library(am_mapping_io src/io LIBS am_mapping_core ${YAML_CPP_LIBRARIES})

# ---- ROS <-> core conversions (include/am_mapping/ros/): a plain library, exported, that the
# mapping and planning nodelet libraries both link. Plugin libraries are never linked
# into one another (class_loader would attribute their nodelet factories to the wrong one).
am_add_library(am_mapping_ros src/ros ROS LIBS am_mapping_core ${catkin_LIBRARIES})

# ---- Nodelets: thin ROS adapters around the core ----
am_add_library(am_mapping_nodelets src/nodelets ROS
  LIBS am_mapping_ros am_mapping_io am_mapping_core ${catkin_LIBRARIES})

# ---- Tools and benchmarks (ROS-free); am_bench_mapping's default map is the repository's ----
am_add_tools(am_mapping_io am_mapping_core DEFINITIONS AM_BENCH_GEB079="${AM_TEST_DATA_DIR}/geb079.bt")

install(TARGETS am_mapping_core am_mapping_io am_mapping_ros am_mapping_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  am_add_core_gtests(am_mapping am_mapping_io am_mapping_core)
  # Every test/*.test is a rostest of the real nodelets, with gtest clients test/ros/*_rostest.cpp.
  find_package(rostest REQUIRED)
  am_add_rostest_clients(am_mapping am_mapping_ros am_mapping_io am_mapping_core)
  file(GLOB AM_MAPPING_ROSTESTS CONFIGURE_DEPENDS test/*.test)
  foreach(t ${AM_MAPPING_ROSTESTS})
    add_rostest(${t} DEPENDENCIES am_mapping_nodelets ${am_mapping_ROSTEST_CLIENTS})
  endforeach()
endif()
