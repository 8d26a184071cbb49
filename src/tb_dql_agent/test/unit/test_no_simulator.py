"""The agent runs on a robot without the simulator: its node and every module of tb_dql_agent.ros import with
tb_stage_sim unimportable (only ~goal_source: world loads a simulated world, where it is chosen)."""

import pkgutil
import subprocess
import sys

import tb_dql_agent.ros

MODULES = sorted(f"tb_dql_agent.ros.{m.name}" for m in pkgutil.iter_modules(tb_dql_agent.ros.__path__))

PROBE = """
import importlib, sys
sys.modules["tb_stage_sim"] = None  # any import of it raises ImportError
for name in sys.argv[1:]:
    importlib.import_module(name)
print(sorted(m for m in sys.modules if m.startswith("tb_stage_sim")))
"""


def test_the_ros_modules_are_found():
    assert {"tb_dql_agent.ros.agent_node", "tb_dql_agent.ros.env", "tb_dql_agent.ros.sync"} <= set(MODULES)


def test_the_agent_node_imports_without_the_simulator():
    done = subprocess.run([sys.executable, "-c", PROBE, *MODULES], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "['tb_stage_sim']"
