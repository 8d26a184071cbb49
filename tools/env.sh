# Source this to work in the workspace: venv python first (it sees Debian's ROS modules), then /usr/bin, then the
# built devel space. The master stays on loopback unless ROS_MASTER_URI/ROS_IP are set on purpose (docs/robot.md).
_tb_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="${TB_VENV:-$_tb_root/.venv}/bin:/usr/bin:$PATH"
export ROS_MASTER_URI="${ROS_MASTER_URI:-http://127.0.0.1:11311}"
export ROS_IP="${ROS_IP:-127.0.0.1}"
export ROS_HOME="${ROS_HOME:-$_tb_root/build/ros_home}"
export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$_tb_root/build/numba_cache}"
export PYTHONDONTWRITEBYTECODE=1
if [ -f "$_tb_root/devel/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_tb_root/devel/setup.bash"
fi
unset _tb_root
