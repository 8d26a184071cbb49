"""Files a package ships (worlds, configs, message definitions), found through the package, as `$(find pkg)` does:
in a devel space that is the source folder, in an install space share/<pkg>. Never through a module's __file__,
which in an install space points into lib/, not at the package's files."""

from __future__ import annotations

import functools
from pathlib import Path


class PackageNotFoundError(LookupError):
    """A ROS package is not on ROS_PACKAGE_PATH (the workspace's setup.bash is not sourced)."""


@functools.cache
def package_dir(package: str) -> Path:
    import rospkg  # plain Python (no master, no rospy): reads ROS_PACKAGE_PATH

    try:
        return Path(rospkg.RosPack().get_path(package))
    except rospkg.ResourceNotFound:
        raise PackageNotFoundError(
            f"ROS package '{package}' not found on ROS_PACKAGE_PATH: source the workspace's setup.bash "
            "(devel/ or install/), or tools/env.sh"
        ) from None


def share(package: str, *parts: str) -> Path:
    """A path inside a package's shared files: share("tb_stage_sim", "worlds", "arena_4x4.yaml")."""
    return package_dir(package).joinpath(*parts)
