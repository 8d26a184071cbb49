"""The update's matrix products by an OpenBLAS of the workspace's own (scipy-openblas64), its kernels named, not
detected.

numpy's OpenBLAS picks its kernels from the CPU at load time, or from OPENBLAS_CORETYPE, so one seed's numbers
depend on the machine and its environment: the same wheel runs its Haswell (AVX2) kernels on one CPU and its
AVX-512 ones (SkylakeX, Cooperlake) on another, and they sum a product's terms in different orders. This module loads a
second OpenBLAS with the kernels a configuration names (`learner.products`):

- `openblas-haswell`: the AVX2 kernels, on any x86-64 CPU with AVX2 and FMA. They are the ones numpy's OpenBLAS ran
  for the runs in docs/results.md, and round as they did, product for product (test_openblas), at less cost a call.
- `openblas-skylakex`: the AVX-512 kernels, on CPUs with AVX-512 (F, CD, BW, DQ, VL): about twice as fast on the
  update's 64 × 364 × 64 products (docs/benchmarks.md), rounding otherwise.

A library's kernels are chosen once, when it loads, so a process runs one of the two; a process that asks for the
other gets an error naming both (a sweep's populations each run in a process of their own). Each member's product is
one single-threaded sgemm call, so it does not depend on K or on the other members.
"""

from __future__ import annotations

import ctypes
import fnmatch
import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit, types

# The learner.products values served here: OpenBLAS's core name, and the CPU features (numpy's names) it needs.
CORES: dict[str, tuple[str, tuple[str, ...]]] = {
    "openblas-haswell": ("Haswell", ("AVX2", "FMA3")),
    "openblas-skylakex": ("SkylakeX", ("AVX512F", "AVX512CD", "AVX512BW", "AVX512DQ", "AVX512VL")),
}

_ROW_MAJOR, NO_TRANS, TRANS = 101, 111, 112


class BlasError(RuntimeError):
    pass


@dataclass(frozen=True)
class Loaded:
    products: str  # the learner.products value
    core: str  # OpenBLAS's name of the kernels it runs


_loaded: Loaded | None = None


# Features a process reports absent whatever the CPU has (numpy's names, space- or comma-separated, `*` globs:
# "AVX512*"), so that every CPU check can be tested as it runs on a CPU without them (test_cpu_masked.py).
MASK_ENV = "TB_CPU_FEATURES_OFF"


def masked(features: dict[str, bool], mask: str) -> dict[str, bool]:
    """`features` with every name `mask` matches set absent."""
    patterns = [p for p in re.split(r"[\s,]+", mask.strip()) if p]
    return {name: have and not any(fnmatch.fnmatchcase(name, p) for p in patterns) for name, have in features.items()}


def cpu_features() -> dict[str, bool]:
    """The CPU's features as numpy's own dispatch reads them (numpy's names: AVX2, FMA3, AVX512F, ...), less those
    TB_CPU_FEATURES_OFF masks."""
    try:
        from numpy._core._multiarray_umath import __cpu_features__  # type: ignore[attr-defined]  # numpy 2
    except ImportError:
        from numpy.core._multiarray_umath import __cpu_features__

    return masked(dict(__cpu_features__), os.environ.get(MASK_ENV, ""))


def _library_path() -> Path:
    import scipy_openblas64

    return Path(scipy_openblas64.get_lib_dir()) / f"lib{scipy_openblas64.get_library()}.so"


def check_cpu(products: str, features: dict[str, bool] | None = None) -> None:
    """That this CPU runs the kernels `products` names (BlasError naming what it lacks), without loading them."""
    if products not in CORES:
        raise ValueError(f"learner.products: expected one of {tuple(CORES)}, got {products!r}")
    needs = CORES[products][1]
    features = cpu_features() if features is None else features
    missing = [f for f in needs if not features.get(f, False)]
    if missing:
        raise BlasError(
            f"learner.products: {products} needs a CPU with {', '.join(needs)}; this one lacks "
            f"{', '.join(missing)} (openblas-haswell, numpy or torch run here)"
        )


def load(products: str, features: dict[str, bool] | None = None) -> Loaded:
    """Load the library with the kernels `products` names (once per process) and return what runs."""
    global _loaded
    if _loaded is not None and _loaded.products == products:  # every update asks: answered before anything else
        return _loaded
    check_cpu(products, features)
    if _loaded is not None:
        raise BlasError(
            f"learner.products: this process's OpenBLAS runs the {_loaded.core} kernels ({_loaded.products}); "
            f"{products} needs a process of its own"
        )
    core = CORES[products][0]
    # OpenBLAS reads its kernels and thread count from the environment once, as it loads; the caller's own values
    # (meant for numpy's copy) are put back after.
    saved = {k: os.environ.get(k) for k in ("OPENBLAS_CORETYPE", "OPENBLAS_NUM_THREADS")}
    os.environ["OPENBLAS_CORETYPE"], os.environ["OPENBLAS_NUM_THREADS"] = core, "1"
    try:
        path = _library_path()  # importing scipy_openblas64 loads the library
        import llvmlite.binding as llvm

        llvm.load_library_permanently(str(path))  # the compiled products call it by symbol
        library = ctypes.CDLL(str(path))  # the same instance: a library loads once
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value
    corename = library.scipy_openblas_get_corename64_
    corename.restype = ctypes.c_char_p
    running = corename().decode()
    if running.lower() != core.lower():
        raise BlasError(f"learner.products: {path.name} runs its {running} kernels, asked for {core}")
    library.scipy_openblas_set_num_threads64_(1)  # one member's product on one thread: a split one rounds otherwise
    _loaded = Loaded(products, running)
    return _loaded


def _require_loaded(caller: str) -> None:
    if _loaded is None:
        raise BlasError(f"openblas.{caller}: no OpenBLAS loaded (openblas.load(learner.products) first)")


_i32, _i64, _f32 = types.int32, types.int64, types.float32
# cblas_sgemm(order, transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc), pointers as 64-bit integers
_sgemm = types.ExternalFunction(
    "scipy_cblas_sgemm64_",
    types.void(_i32, _i32, _i32, _i64, _i64, _i64, _f32, _i64, _i64, _i64, _i64, _f32, _i64, _i64),
)


@njit(cache=True)
def _layout(x):  # pragma: no cover - compiled
    """How sgemm reads the (K, rows, columns) operand x's matrices as they lie: (transpose flag, leading
    dimension), or (-1, 0) when neither way."""
    s1, s2 = x.strides[1], x.strides[2]
    if s2 == 4 and s1 % 4 == 0 and s1 >= 4 * x.shape[2]:
        return NO_TRANS, s1 // 4
    if s1 == 4 and s2 % 4 == 0 and s2 >= 4 * x.shape[1]:
        return TRANS, s2 // 4
    return -1, 0


@njit(cache=True, inline="always")
def gemm(ta, tb, m, n, k, a, lda, b, ldb, c, ldc):  # pragma: no cover - compiled
    """c = op(a) @ op(b), matrices row by row at the addresses a, b and c: one single-threaded sgemm call of the
    loaded library (load() first), for compiled callers."""
    _sgemm(_ROW_MAJOR, ta, tb, m, n, k, np.float32(1.0), a, lda, b, ldb, np.float32(0.0), c, ldc)


# The operands' layouts and addresses are read here rather than in Python, where each array's `.ctypes` costs more
# than a small product
@njit(cache=True)
def _stacked(a, b, c):  # pragma: no cover - compiled
    """c[i] = a[i] @ b[i], one sgemm call each; False (nothing computed) when sgemm cannot read an operand as it
    lies."""
    ta, lda = _layout(a)
    tb, ldb = _layout(b)
    if ta < 0 or tb < 0:
        return False
    m, k, n = a.shape[1], a.shape[2], b.shape[2]
    a_at, b_at, c_at, ldc = a.ctypes.data, b.ctypes.data, c.ctypes.data, c.strides[1] // 4
    for i in range(a.shape[0]):
        gemm(ta, tb, m, n, k, a_at + i * a.strides[0], lda, b_at + i * b.strides[0], ldb, c_at + i * c.strides[0], ldc)
    return True


def matmul(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> np.ndarray:
    """np.matmul(a, b, out=out) for float32 (K, m, k) @ (K, k, n) into (K, m, n) whose matrices lie row by row (a
    view of flat rows, as the gradients' are), by the loaded library (load() first)."""
    _require_loaded("matmul")
    if a.dtype != np.float32 or b.dtype != np.float32 or out.dtype != np.float32:
        raise ValueError(f"openblas.matmul: float32 operands expected, got {a.dtype}, {b.dtype}, {out.dtype}")
    count, m, k = a.shape
    n = b.shape[2]
    if b.shape[:2] != (count, k) or out.shape != (count, m, n):
        raise ValueError(f"openblas.matmul: shapes {a.shape} @ {b.shape} into {out.shape}")
    if out.strides[2] != 4 or out.strides[1] % 4 or out.strides[1] < 4 * n:  # each member's result row by row
        raise ValueError(f"openblas.matmul: the result's matrices must be row-major, got strides {out.strides}")
    if not _stacked(a, b, out):  # an operand's matrices lie neither way: a contiguous copy of it
        _stacked(_readable(a), _readable(b), out)
    return out


def _readable(x: np.ndarray) -> np.ndarray:
    return x if _layout(x)[0] >= 0 else np.ascontiguousarray(x)


_sdot = types.ExternalFunction("scipy_cblas_sdot64_", types.float32(_i64, _i64, _i64, _i64, _i64))


@njit(cache=True, inline="always")
def self_dot(n, x):  # pragma: no cover - compiled
    """The dot product of the n float32s at address x with themselves, by the loaded library's sdot."""
    return _sdot(n, x, 1, x, 1)


def product(products: str) -> Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """The Product (fused.py) of an OpenBLAS learner.products value, its library loaded."""
    load(products)
    return matmul
