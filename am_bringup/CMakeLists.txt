cmake_minimum_required(VERSION 3.10)
project(am_bringup)

find_package(catkin REQUIRED)
catkin_package()

# config/ and rviz/ live at the repository top level; am_bringup/config and am_bringup/rviz
# are symlinks to them, so $(find am_bringup)/config works in the devel space, and the
# real files are installed into share/am_bringup/ for the install space.
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../rviz/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/rviz)
# Files only: importing the scripts from the tests leaves a __pycache__/ folder beside them.
file(GLOB AM_BRINGUP_SCRIPTS LIST_DIRECTORIES false CONFIGURE_DEPENDS scripts/*)
if(AM_BRINGUP_SCRIPTS)
  install(PROGRAMS ${AM_BRINGUP_SCRIPTS} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB AM_BRINGUP_ROSTESTS CONFIGURE_DEPENDS test/*.test)
  foreach(t ${AM_BRINGUP_ROSTESTS})
    add_rostest(${t})
  endforeach()
endif()
