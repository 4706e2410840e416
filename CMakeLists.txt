cmake_minimum_required(VERSION 3.0.2)
project(peppertrace)

# A pure-Python package: message and rospy dependencies are run-time only (package.xml).
find_package(catkin REQUIRED)

# The Python package lives in src/peppertrace (setup.py), so catkin puts it on the
# workspace's PYTHONPATH exactly as `pip install -e .` does outside a workspace.
catkin_python_setup()

catkin_package()

file(GLOB PEPPERTRACE_NODES ${PROJECT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${PEPPERTRACE_NODES}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config statecharts
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB PEPPERTRACE_ROSTESTS ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  foreach(T ${PEPPERTRACE_ROSTESTS})
    add_rostest(${T})
  endforeach()
endif()
