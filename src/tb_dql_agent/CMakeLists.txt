cmake_minimum_required(VERSION 3.10)
project(tb_dql_agent)

find_package(catkin REQUIRED COMPONENTS rospy tb_msgs tb_stage_sim)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rospy tb_msgs tb_stage_sim)

catkin_install_python(PROGRAMS nodes/dql_agent_node nodes/train nodes/record_bag nodes/live_view
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/ros_matches_in_process.test)
  add_rostest(test/ros_matches_in_process.test ARGS pose_frame:=odom)
  add_rostest(test/record.test)
  add_rostest(test/record_full_disk.test)
  add_rostest(test/kill_resume.test)
  add_rostest(test/faults.test)
  add_rostest(test/robot.test)
  add_rostest(test/robot.test ARGS goal_source:=list assist:=false)
endif()
