# Build helpers shared by the am_planner packages. am_mapping include()s this file itself;
# as catkin_package(CFG_EXTRAS) it reaches every package that does
# find_package(catkin COMPONENTS am_mapping ...) (devel and install space alike).
# Each helper globs the calling package's own folders and names targets <prefix>_<file>.

# Our own code only: warnings as the project's bar, third-party headers as SYSTEM.
set(AM_WARNINGS -Wall -Wextra)

# am_mapping's test and benchmark data (geb079.bt, see test/data/README.md), in the
# repository: nothing is read from outside it.
if(PROJECT_NAME STREQUAL "am_mapping")
  set(AM_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endif()

# am_add_library(<name> <folder> [ROS] [SYSTEM_INCLUDES <dirs...>] LIBS <libs...>)
# A library of every <folder>/*.cpp: the package's include/ (PUBLIC), SYSTEM_INCLUDES
# (SYSTEM PUBLIC), linked PUBLIC to LIBS, warnings as the project's bar. Only a ROS library
# sees catkin's headers (SYSTEM, PRIVATE) and is built after the generated messages; the
# ROS-free core and I/O libraries never do.
function(am_add_library name folder)
  cmake_parse_arguments(AM "ROS" "" "SYSTEM_INCLUDES;LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(${name} ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  if(AM_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM PUBLIC ${AM_SYSTEM_INCLUDES})
  endif()
  target_link_libraries(${name} PUBLIC ${AM_LIBS})
  target_compile_options(${name} PRIVATE ${AM_WARNINGS})
  if(AM_ROS)
    target_include_directories(${name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    add_dependencies(${name} ${catkin_EXPORTED_TARGETS})
  endif()
endfunction()

# am_add_tools(<libs...> [DEFINITIONS <defs...>])
# Every src/tools/<name>.cpp is one executable <name> (ROS-free), installed to the package's bin.
function(am_add_tools)
  cmake_parse_arguments(AM "" "" "DEFINITIONS" ${ARGN})
  file(GLOB tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tools/*.cpp)
  foreach(tool_src ${tool_srcs})
    get_filename_component(tool ${tool_src} NAME_WE)
    add_executable(${tool} ${tool_src})
    target_link_libraries(${tool} ${AM_UNPARSED_ARGUMENTS})
    target_compile_options(${tool} PRIVATE ${AM_WARNINGS})
    if(AM_DEFINITIONS)
      target_compile_definitions(${tool} PRIVATE ${AM_DEFINITIONS})
    endif()
    install(TARGETS ${tool} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endfunction()

# am_add_core_gtests(<prefix> <libs...> [DEFINITIONS <defs...>])
# Every test/core/<name>_test.cpp is one gtest <prefix>_<name>_test of the ROS-free core, run
# in the package's test/ folder, with AM_CONFIG_DIR (and, in am_mapping, AM_TEST_DATA_DIR)
# defined. Without GTest catkin_add_gtest() only warns and makes no target, so configure
# goes on without the tests.
function(am_add_core_gtests prefix)
  cmake_parse_arguments(AM "" "" "DEFINITIONS" ${ARGN})
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/core/*_test.cpp)
  foreach(test_src ${test_srcs})
    get_filename_component(test_name ${test_src} NAME_WE)
    set(target ${prefix}_${test_name})
    catkin_add_gtest(${target} ${test_src} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
    if(NOT TARGET ${target})
      continue()
    endif()
    target_link_libraries(${target} ${AM_UNPARSED_ARGUMENTS} ${GTEST_MAIN_LIBRARIES})
    target_compile_options(${target} PRIVATE ${AM_WARNINGS})
    target_compile_definitions(${target} PRIVATE
      AM_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config"
      ${AM_DEFINITIONS})
    if(AM_TEST_DATA_DIR)
      target_compile_definitions(${target} PRIVATE AM_TEST_DATA_DIR="${AM_TEST_DATA_DIR}")
    endif()
  endforeach()
endfunction()

# am_add_rostest_clients(<prefix> <libs...>)
# Every test/ros/<name>_rostest.cpp is one gtest client executable <prefix>_<name>_rostest for
# the package's rostests, built with `tests`. The target names are returned in
# <prefix>_ROSTEST_CLIENTS (for add_rostest(... DEPENDENCIES)).
function(am_add_rostest_clients prefix)
  set(${prefix}_ROSTEST_CLIENTS "" PARENT_SCOPE)
  if(NOT GTEST_FOUND)
    message(WARNING "skipping the rostest clients of ${PROJECT_NAME}: GTest was not found")
    return()
  endif()
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*_rostest.cpp)
  set(targets "")
  foreach(test_src ${test_srcs})
    get_filename_component(test_name ${test_src} NAME_WE)
    set(target ${prefix}_${test_name})
    add_executable(${target} ${test_src})
    target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${GTEST_INCLUDE_DIRS})
    target_link_libraries(${target} ${ARGN} ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
    target_compile_options(${target} PRIVATE ${AM_WARNINGS})
    add_dependencies(${target} ${catkin_EXPORTED_TARGETS})
    add_dependencies(tests ${target})
    list(APPEND targets ${target})
  endforeach()
  set(${prefix}_ROSTEST_CLIENTS ${targets} PARENT_SCOPE)
endfunction()
