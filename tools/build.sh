#!/usr/bin/env bash
# catkin_make in Release. On a fresh tree the first configure runs before devel/ exists, so catkin caches an
# environment without the devel space on PYTHONPATH, and every test it runs then misses the generated messages:
# configure once more with the devel space sourced.
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
args=(-DCMAKE_BUILD_TYPE=Release "-DPYTHON_EXECUTABLE=$root/.venv/bin/python3" -DCATKIN_ENABLE_TESTING=ON "$@")
# shellcheck disable=SC1091
source tools/env.sh
catkin_make "${args[@]}"
cached=build/catkin_generated/setup_cached.sh
if grep -q '^export PYTHONPATH=' "$cached" && ! grep -q "^export PYTHONPATH=.*$root/devel" "$cached"; then
  # shellcheck disable=SC1091
  source tools/env.sh
  catkin_make --force-cmake "${args[@]}"
fi
# Compile tb_slam's and the learner's numba kernels into the cache now, not on a node's first scan or update (with
# the devel space that the build just made: the environment sourced above may predate it).
# shellcheck disable=SC1091
source tools/env.sh
python -m tb_slam.warmup
python -m tb_dql_agent.warmup
