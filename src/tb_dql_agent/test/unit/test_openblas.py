"""The update's products by the workspace's OpenBLAS with named kernels (tb_dql_agent.openblas). Where a test needs
numpy's OpenBLAS on given kernels, or the other kernel set, it runs in a process of its own: a library picks its
kernels once, as it loads."""

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from tb_dql_agent import openblas

pytestmark = pytest.mark.cpu  # CPU-dependent: test_cpu_masked.py runs these again as on a CPU without AVX-512

AVX512 = all(openblas.cpu_features().get(f, False) for f in openblas.CORES["openblas-skylakex"][1])

HELPERS = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tb_bringup", "test", "unit")  # bringup_helpers

# Every product td_update makes, as it makes them: (a, b) over K = 3 members, transposed views as they are.
SHAPES = """
import numpy as np
rng = np.random.default_rng(1)
K = 3
flat = (rng.standard_normal((K, 364 * 64 + 64 + 64 * 64 + 64 + 5 * 64 + 5)) * 0.1).astype(np.float32)
w1 = flat[:, : 364 * 64].reshape(K, 64, 364)
w2 = flat[:, 364 * 64 + 64 : 364 * 64 + 64 + 4096].reshape(K, 64, 64)
w3 = flat[:, 364 * 64 + 64 + 4096 + 64 : 364 * 64 + 64 + 4096 + 64 + 320].reshape(K, 5, 64)
t = lambda x: np.swapaxes(x, -1, -2)
obs = rng.random((K, 64, 364), dtype=np.float32)
h = np.maximum(rng.standard_normal((K, 64, 64)).astype(np.float32), 0)
dq, dz = rng.standard_normal((K, 64, 5)).astype(np.float32), rng.standard_normal((K, 64, 64)).astype(np.float32)
CASES = [(obs, t(w1)), (h, t(w2)), (h, t(w3)), (dq, w3), (dz, w2), (dz, obs), (t(dz), h), (t(dq), h)]
"""


def run(script: str, **env: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(script)],
        env={**os.environ, **env},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_the_haswell_kernels_round_every_product_of_the_update_as_numpys_haswell_kernels():
    """The documented runs' numbers come from numpy's OpenBLAS on its Haswell kernels: the workspace's library on
    the same kernels gives the same bits, whatever its version."""
    out = run(
        SHAPES
        + """
from tb_dql_agent import openblas
print(openblas.load("openblas-haswell").core)
for a, b in CASES:
    want = np.matmul(a, b)
    got = openblas.matmul(a, b, np.empty_like(want))
    print(np.array_equal(got, want), a.shape, b.shape)
""",
        OPENBLAS_CORETYPE="Haswell",
        OPENBLAS_NUM_THREADS="1",
    )
    lines = out.split("\n")
    assert lines[0] == "Haswell"
    assert len(lines[1:-1]) == 8 and all(line.startswith("True") for line in lines[1:-1]), out


@pytest.mark.skipif(not AVX512, reason="the CPU has no AVX-512")
def test_the_avx512_kernels_agree_to_rounding_and_part_in_bits():
    out = run(
        SHAPES
        + """
from tb_dql_agent import openblas
print(openblas.load("openblas-skylakex").core)
for a, b in CASES:
    want = np.matmul(a.astype(np.float64), b.astype(np.float64))
    got = openblas.matmul(a, b, np.empty(want.shape, np.float32))
    print(float(np.abs(got - want).max() / np.abs(want).max()), np.array_equal(got, np.matmul(a, b)))
""",
        OPENBLAS_CORETYPE="Haswell",
        OPENBLAS_NUM_THREADS="1",
    )
    lines = out.split("\n")
    assert lines[0] == "SkylakeX"
    rows = [line.split() for line in lines[1:-1]]
    assert len(rows) == 8 and all(float(error) < 1e-6 for error, _ in rows), out
    assert any(same == "False" for _, same in rows), "the AVX-512 kernels sum in another order than numpy's AVX2 ones"


@pytest.mark.skipif(not AVX512, reason="the CPU has no AVX-512")
def test_a_process_runs_one_kernel_set_and_refuses_the_other_by_name():
    out = run(
        """
from tb_dql_agent import openblas
openblas.load("openblas-skylakex")
assert openblas.load("openblas-skylakex").core == "SkylakeX"  # asked again: the same
try:
    openblas.load("openblas-haswell")
except openblas.BlasError as e:
    print(e)
"""
    )
    assert out.strip() == (
        "learner.products: this process's OpenBLAS runs the SkylakeX kernels (openblas-skylakex); "
        "openblas-haswell needs a process of its own"
    )


# An AVX-512 CPU short of two of the features, whatever this host has: the check reads only what it is given.
PARTIAL_AVX512 = {"AVX2": True, "FMA3": True, "AVX512F": True, "AVX512CD": True, "AVX512DQ": True}


def test_kernels_the_cpu_lacks_are_refused_naming_what_is_missing():
    features = {**PARTIAL_AVX512, "AVX512BW": False, "AVX512VL": False}
    with pytest.raises(
        openblas.BlasError,
        match=r"openblas-skylakex needs a CPU with .*; this one lacks AVX512BW, "
        r"AVX512VL \(openblas-haswell, numpy or torch run here\)",
    ):
        openblas.load("openblas-skylakex", features)
    with pytest.raises(openblas.BlasError, match=r"this one lacks AVX512F, AVX512CD, AVX512BW, AVX512DQ, AVX512VL"):
        openblas.check_cpu("openblas-skylakex", {"AVX2": True, "FMA3": True})  # an AVX2 CPU: all five


def test_the_mask_reports_features_absent_and_leaves_the_rest():
    host = {"AVX2": True, "FMA3": True, "AVX512F": True, "AVX512BW": True, "AVX512VL": False}
    assert openblas.masked(host, "AVX512*") == {**host, "AVX512F": False, "AVX512BW": False}
    assert openblas.masked(host, " AVX512F, FMA3 ") == {**host, "AVX512F": False, "FMA3": False}
    assert openblas.masked(host, "") == host


def test_an_unknown_kernel_set_and_wrong_operands_are_errors_naming_them():
    with pytest.raises(ValueError, match=r"expected one of \('openblas-haswell', 'openblas-skylakex'\), got 'zen'"):
        openblas.load("zen")
    openblas.load("openblas-haswell")  # this process's (the default config's)
    a = np.zeros((2, 4, 3), np.float32)
    with pytest.raises(ValueError, match=r"shapes \(2, 4, 3\) @ \(2, 4, 3\) into \(2, 4, 3\)"):
        openblas.matmul(a, a, np.empty((2, 4, 3), np.float32))
    with pytest.raises(ValueError, match=r"the result's matrices must be row-major, got strides \(80, 4, 16\)"):
        openblas.matmul(a, np.zeros((2, 3, 5), np.float32), np.empty((2, 5, 4), np.float32).transpose(0, 2, 1))
    with pytest.raises(ValueError, match="float32 operands expected, got float64"):
        openblas.matmul(a.astype(np.float64), np.zeros((2, 3, 5), np.float32), np.empty((2, 4, 5), np.float32))


def test_an_operand_no_blas_layout_reads_is_copied_not_misread():
    """Every other column: neither sgemm layout; the product is still the product."""
    openblas.load("openblas-haswell")
    rng = np.random.default_rng(4)
    a = rng.standard_normal((2, 8, 12)).astype(np.float32)[:, :, ::2]
    b = rng.standard_normal((2, 6, 5)).astype(np.float32)
    got = openblas.matmul(a, b, np.empty((2, 8, 5), np.float32))
    np.testing.assert_allclose(got, np.matmul(a, b), rtol=1e-6, atol=1e-6)


@pytest.mark.skipif(not AVX512, reason="the CPU has no AVX-512")
def test_training_on_the_avx512_kernels_reruns_bit_identical_and_a_population_member_equals_its_run_alone(tmp_path):
    """What the default products promise (test_population) holds for the AVX-512 ones: a rerun gives the same files,
    and a population member writes what its run alone writes."""
    out = run(
        f"""
import filecmp, sys
from pathlib import Path
sys.path.insert(0, {HELPERS!r})
from bringup_helpers import small_config
from tb_bringup.train import build
from tb_stage_sim.config import SimConfig
from tb_dql_agent.checkpoint import load_checkpoint
from tb_dql_agent.population import train_population
from tb_dql_agent.trainer import RunFiles, train
from tb_dql_agent import openblas
out = Path({str(tmp_path)!r})
make = lambda seed: build(small_config(run={{"seed": seed}}, learner={{"products": "openblas-skylakex"}}), SimConfig())
train_population([RunFiles(make(s), out / "population" / f"s{{s}}") for s in (1, 2)])
for s in (1, 2):
    train(make(s), out / "alone" / f"s{{s}}")
train(make(1), out / "again")
q = lambda run: load_checkpoint(run / "checkpoint.pt")["agent"]["q"]
same = lambda a, b: filecmp.cmp(a / "metrics.csv", b / "metrics.csv", shallow=False) and all(
    (q(a)[k] == q(b)[k]).all() for k in q(b)
)
print(openblas.load("openblas-skylakex").core)
print(same(out / "population" / "s1", out / "alone" / "s1"), same(out / "population" / "s2", out / "alone" / "s2"))
print(same(out / "alone" / "s1", out / "again"))
"""
    )
    assert out.split("\n")[:3] == ["SkylakeX", "True True", "True"], out


def train_small(out, products: str, numpy_kernels: str) -> None:
    """A small in-process run (seed 4) on `products`, numpy's own OpenBLAS on `numpy_kernels`, in its own process."""
    run(
        f"""
import sys
from pathlib import Path
sys.path.insert(0, {HELPERS!r})
from bringup_helpers import small_config
from tb_bringup.train import build
from tb_stage_sim.config import SimConfig
from tb_dql_agent.trainer import train
train(build(small_config(run={{"seed": 4}}, learner={{"products": {products!r}}}), SimConfig()), Path({str(out)!r}))
""",
        OPENBLAS_CORETYPE=numpy_kernels,
        OPENBLAS_NUM_THREADS="1",
    )


def test_a_run_on_the_haswell_kernels_writes_what_numpys_haswell_kernels_wrote(tmp_path):
    """The default products reproduce a run made with numpy's products on the Haswell kernels, file for file (the
    loss column included), and on a CPU where numpy's OpenBLAS would run other kernels, they still do."""
    train_small(tmp_path / "numpy", "numpy", "Haswell")
    train_small(tmp_path / "default", "openblas-haswell", "Haswell")
    want = (tmp_path / "numpy" / "metrics.csv").read_text()
    assert len(want.splitlines()) > 2 and (tmp_path / "default" / "metrics.csv").read_text() == want
    if AVX512:
        train_small(tmp_path / "numpy_avx512", "numpy", "SkylakeX")
        train_small(tmp_path / "default_avx512", "openblas-haswell", "SkylakeX")
        assert (tmp_path / "default_avx512" / "metrics.csv").read_text() == want
        # the runs a machine's own kernels give are other runs: what the named kernels are for
        assert (tmp_path / "numpy_avx512" / "metrics.csv").read_text() != want
