# One finished training or evaluation episode of the DQL agent.
std_msgs/Header header
uint32 episode
uint32 steps
uint32 goals              # goals reached in this episode
bool collision
bool timeout
uint32 violations         # steps at which the last 7 actions all turned the same way
float64 epsilon           # the exploration rate the episode was played with
float64 goal_rate         # cumulative goals reached / goals assigned
float64 goal_rate_trend   # this episode's goal rate minus the previous one
string decision           # what the exploration method did to epsilon: decay, raise, keep, eval
float64 episode_return
float64 loss
uint32 total_goals
uint64 env_steps
uint32 assisted_steps     # steps driven by another controller (DWA arbiter); 0 without one
uint32 takeovers          # times that controller took over from the DQN (runs of assisted steps)
uint32 assisted_goals     # goals reached on steps that controller drove
float64 mean_max_q       # the largest Q-value averaged over the episode's greedy steps (NaN: none greedy)
uint32 held_steps         # steps a person held (e-stop, teleop): not counted in steps, nothing learned from them
string method
int64 seed
