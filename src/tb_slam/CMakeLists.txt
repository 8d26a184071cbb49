cmake_minimum_required(VERSION 3.10)
project(tb_slam)

find_package(catkin REQUIRED COMPONENTS rospy)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rospy)

catkin_install_python(PROGRAMS nodes/slam_node nodes/map_server nodes/map_saver
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/map_server.test)
  add_rostest(test/bad_input.test)
endif()
