"""Shared by every package's pytest suite (`make test-core` runs them all from here)."""

from hypothesis import settings

# Property-based tests draw the same examples on every run: a red CI must be reproducible, not luck.
settings.register_profile("tb_dql", max_examples=120, deadline=None, derandomize=True, database=None)
settings.load_profile("tb_dql")
# `pytest --hypothesis-profile=explore`: many fresh random examples, to look for new failures
settings.register_profile("explore", max_examples=1500, deadline=None)
