"""Python view of tb_dwa_core, the DWA arbiter's ROS-free policy (the extension module `_core`, built by catkin)."""

from tb_dwa_assist._core import (
    ArbiterParams,
    AssistController,
    Takeover,
    closest_return,
    judge_drive_home,
    param_names,
)

__all__ = ["ArbiterParams", "AssistController", "Takeover", "closest_return", "judge_drive_home", "param_names"]
