"""Atomic checkpoints loaded with torch.load(weights_only=True): a crash mid-write leaves the previous one intact,
and a checksum over the contents catches a damaged file that torch would load (its zip reader checks no CRCs)."""

from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path

import torch


class CheckpointError(RuntimeError):
    """A checkpoint that is missing, unreadable or does not match the configuration."""


FORMAT = "tb_dql_agent/1"


def _feed(h, obj) -> None:
    if isinstance(obj, torch.Tensor):
        t = obj.detach().cpu().contiguous()
        h.update(f"T{t.dtype}{tuple(t.shape)}".encode())
        if t.numel():  # an empty tensor's strides may be 0, which a byte view refuses
            h.update(t.reshape(-1).view(torch.uint8).numpy())
    elif isinstance(obj, dict):
        h.update(f"D{len(obj)}".encode())
        for k in sorted(obj, key=repr):
            h.update(repr(k).encode())
            _feed(h, obj[k])
    elif isinstance(obj, list | tuple):
        h.update(f"L{len(obj)}".encode())
        for v in obj:
            _feed(h, v)
    else:
        h.update(repr(obj).encode())


def digest(state: dict) -> str:
    """SHA-256 (hardware-accelerated here, faster than blake2b) over every tensor's bytes and every other value, in
    a fixed order."""
    h = hashlib.sha256()
    _feed(h, {k: v for k, v in state.items() if k != "digest"})
    return h.hexdigest()


def save_checkpoint(state: dict, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            try:
                full = {"format": FORMAT, **state}
                torch.save({**full, "digest": digest(full)}, f)
            except RuntimeError:
                # torch's zip writer reports a refused write (full disk, file size limit) as a RuntimeError
                # about stream positions; one more byte written directly gives the system's own reason.
                f.write(b"\0")
                f.flush()
                raise
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError | RuntimeError):
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)[:200]
            raise CheckpointError(f"{path}: could not write checkpoint: {reason}; previous one kept") from None
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    # A writer killed mid-save (kill -9, power loss) leaves its temporary file: with the replay that is gigabytes.
    for stale in path.parent.glob(f".{path.name}.*.tmp"):
        stale.unlink(missing_ok=True)
    return path


def load_checkpoint(path: str | Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no checkpoint there")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for truncated or foreign files
        raise CheckpointError(f"{path}: not a readable checkpoint ({type(exc).__name__}: {str(exc)[:200]})") from None
    if not isinstance(state, dict) or state.get("format") != FORMAT:
        got = state.get("format") if isinstance(state, dict) else type(state).__name__
        raise CheckpointError(f"{path}: expected checkpoint format {FORMAT!r}, got {got!r}")
    if "digest" in state and state["digest"] != digest(state):  # checkpoints from before the checksum have none
        raise CheckpointError(f"{path}: the contents do not match the checkpoint's checksum: a damaged file")
    return state
