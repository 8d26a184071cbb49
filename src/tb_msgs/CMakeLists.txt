cmake_minimum_required(VERSION 3.10)
project(tb_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)

add_message_files(FILES Collision.msg EpisodeMetrics.msg ArbiterState.msg DwaCandidates.msg AgentStep.msg)
add_service_files(FILES Teleport.srv SetGoal.srv)
add_action_files(FILES DriveHome.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
