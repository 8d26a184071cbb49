"""The agent on a ROS graph: its node, the Env it trains through, and the pieces that Env is made of. These modules
import rospy (config excepted) and are used by the node only; the core modules never import them. None needs a
simulator: only the goal source `world` loads one, where it is chosen."""
