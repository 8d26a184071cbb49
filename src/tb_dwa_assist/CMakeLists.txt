cmake_minimum_required(VERSION 3.10)
project(tb_dwa_assist)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS roscpp actionlib geometry_msgs nav_msgs sensor_msgs std_msgs tf2 tf2_ros
  tf2_geometry_msgs tf2_msgs tb_msgs diagnostic_msgs)

catkin_python_setup()
catkin_package(INCLUDE_DIRS include LIBRARIES tb_dwa_core)

# The planner core: plain C++17, no ROS headers.
add_library(tb_dwa_core src/grid.cpp src/obstacles.cpp src/trajectory.cpp src/window.cpp src/critics.cpp
  src/dwa.cpp src/astar.cpp src/stuck.cpp src/params.cpp src/takeover.cpp src/arbiter.cpp src/arbitration.cpp src/freshness.cpp
  src/stamps.cpp src/hold.cpp src/sensor_log.cpp)
target_include_directories(tb_dwa_core PUBLIC include)
# The core is ours alone, so every warning is an error there (ROS headers in the node are not held to it).
target_compile_options(tb_dwa_core PRIVATE -Werror -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Nothing interposes the core's functions: let the compiler inline them within a file (-fPIC forbids it otherwise).
target_compile_options(tb_dwa_core PRIVATE -fno-semantic-interposition)

# The node and its message and parameter translations: ROS-side, kept out of the core.
add_executable(dwa_arbiter src/dwa_arbiter_node.cpp src/ros_conversions.cpp src/sensor_inputs.cpp src/tf_poses.cpp
                           src/decision_outputs.cpp)
target_include_directories(dwa_arbiter PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(dwa_arbiter tb_dwa_core ${catkin_LIBRARIES})
add_dependencies(dwa_arbiter ${catkin_EXPORTED_TARGETS})
install(TARGETS dwa_arbiter tb_dwa_core RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The same core for Python (tb_dwa_assist._core): in-process runs compose it with the simulator and the agent.
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_core src/python_bindings.cpp)
target_link_libraries(_core PRIVATE tb_dwa_core)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
install(TARGETS _core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

add_executable(bench_dwa bench/bench_dwa.cpp)
target_link_libraries(bench_dwa tb_dwa_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_dwa_core test/test_window.cpp test/test_trajectory.cpp test/test_critics.cpp
    test/test_dwa.cpp test/test_astar.cpp test/test_grid.cpp test/test_params.cpp test/test_arbiter.cpp
    test/test_arbitration.cpp test/test_hold.cpp
    test/test_freshness.cpp test/test_stamps.cpp test/test_sensor_log.cpp test/test_closed_loop.cpp test/main.cpp)
  target_link_libraries(test_dwa_core tb_dwa_core)
  catkin_add_gtest(test_ros_conversions test/test_ros_conversions.cpp src/ros_conversions.cpp test/main.cpp)
  target_include_directories(test_ros_conversions PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_ros_conversions tb_dwa_core ${catkin_LIBRARIES})
  add_dependencies(test_ros_conversions ${catkin_EXPORTED_TARGETS})
  find_package(rostest REQUIRED)
  add_rostest(test/walls.test)
  add_rostest(test/walls.test ARGS arbiter:=false)
  add_rostest(test/drive_home.test)
  add_rostest(test/bad_input.test)
  add_rostest(test/sensors.test)
  add_rostest(test/skew.test ARGS offset:=0.2 refuses:=false)
  add_rostest(test/skew.test ARGS offset:=0.7 refuses:=true)
endif()
