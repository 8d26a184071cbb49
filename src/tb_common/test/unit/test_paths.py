import pytest

from tb_common.paths import PackageNotFoundError, share


def test_shipped_files_are_found_through_their_package():
    assert share("tb_stage_sim", "worlds", "arena_4x4.yaml").is_file()
    assert share("tb_msgs", "msg", "EpisodeMetrics.msg").is_file()


def test_an_unknown_package_says_what_to_source():
    with pytest.raises(PackageNotFoundError, match="no_such_pkg.*setup.bash"):
        share("no_such_pkg", "x")
