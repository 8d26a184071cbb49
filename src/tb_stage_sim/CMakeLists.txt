cmake_minimum_required(VERSION 3.10)
project(tb_stage_sim)

find_package(catkin REQUIRED COMPONENTS rospy tb_msgs)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rospy tb_msgs)

catkin_install_python(PROGRAMS nodes/stage_sim_node nodes/scripted_driver nodes/render_world nodes/world_map_server
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config worlds DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/scan_rate.test)
  add_rostest(test/scan_rate.test ARGS real_time_factor:=10.0)
  add_rostest(test/scan_rate_load.test)
  add_rostest(test/lockstep.test)
  add_rostest(test/services.test)
  add_rostest(test/bad_input.test)
endif()
