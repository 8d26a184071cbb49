"""Every CPU-dependent test (marker `cpu`) again, in a process that sees a CPU without AVX-512: the suite must pass on
any x86-64 with AVX2, not only on the machine CI happens to run on. The AVX-512 features are masked through
tb_dql_agent.openblas's TB_CPU_FEATURES_OFF (what every CPU check reads) and numpy's OpenBLAS is held on its AVX2
kernels with OpenBLAS's own OPENBLAS_CORETYPE."""

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NO_AVX512 = {"TB_CPU_FEATURES_OFF": "AVX512*", "OPENBLAS_CORETYPE": "Haswell", "OPENBLAS_NUM_THREADS": "1"}


def run(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, *args],
        cwd=ROOT,
        env={**os.environ, **NO_AVX512},
        capture_output=True,
        text=True,
        timeout=900,
    )


def test_the_masked_process_sees_no_avx512_and_refuses_its_kernels():
    done = run(
        [
            "-c",
            "from tb_dql_agent import openblas\n"
            "f = openblas.cpu_features()\n"
            "print(sorted(k for k, v in f.items() if k.startswith('AVX512') and v), f['AVX2'])\n"
            "try:\n"
            "    openblas.check_cpu('openblas-skylakex')\n"
            "except openblas.BlasError as e:\n"
            "    print(e)\n",
        ]
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "[] True"
    assert "this one lacks AVX512F, AVX512CD, AVX512BW, AVX512DQ, AVX512VL" in lines[1]


def test_every_cpu_dependent_test_passes_on_a_cpu_without_avx512():
    done = run(["-m", "pytest", "-m", "cpu", "-q", "-p", "no:cacheprovider", "-rs"])
    out = done.stdout + done.stderr
    assert done.returncode == 0, out[-4000:]
    counts = {word: int(n) for n, word in re.findall(r"(\d+) (passed|skipped|failed|deselected)", out)}
    assert counts.get("passed", 0) >= 6, out[-2000:]
    # the AVX-512 kernels' own tests cannot run there, and say why
    assert counts.get("skipped", 0) >= 3 and out.count("the CPU has no AVX-512") >= 3, out[-2000:]
