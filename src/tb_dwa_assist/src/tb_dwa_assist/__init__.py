"""Python view of tb_dwa_core, the DWA arbiter's ROS-free policy (the extension module `_core`, built by catkin)."""

from tb_dwa_assist._core import (
    ArbiterParams,
    Arbitration,
    AssistController,
    DriveHome,
    Takeover,
    closest_return,
    param_names,
)

__all__ = ["ArbiterParams", "Arbitration", "AssistController", "DriveHome", "Takeover", "closest_return", "param_names"]
