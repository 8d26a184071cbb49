cmake_minimum_required(VERSION 3.10)
project(tb_dql_agent)

find_package(catkin REQUIRED COMPONENTS rospy tb_msgs)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rospy tb_msgs)

catkin_install_python(PROGRAMS nodes/dql_agent_node DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
