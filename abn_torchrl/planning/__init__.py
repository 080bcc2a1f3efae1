"""Path planning for the robot's centre in a 2-D room."""

from abn_torchrl.planning.rrt_star import (
    PathNotFound,
    PlannerConfig,
    plan_path,
    split_path,
)

__all__ = ["PathNotFound", "PlannerConfig", "plan_path", "split_path"]
