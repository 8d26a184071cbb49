# One step of the DQL agent, published after it (ROBOTIS's /get_action carries action, score and reward).
std_msgs/Header header
uint32 episode
uint32 step               # within the episode, from 1
uint8 action              # the DQN's choice, 0..4
int8 credited             # the action stored with the step's reward; -1: none (a DWA command no action expresses)
bool assisted             # the DWA arbiter drove this step
float64 reward
float64 episode_return    # the return so far
float64 max_q             # the largest Q-value when the action was greedy; NaN when it was random
