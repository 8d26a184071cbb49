"""ROS-free core of the DQL agent: task (state, reward, termination), learner, exploration methods, training loop."""
