"""Maps on disk in map_server's format: an image (PGM by default) and a YAML with image, resolution, origin, negate,
occupied_thresh, free_thresh (and optionally mode: trinary | scale | raw)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import yaml

from tb_slam.grid import FREE, OCCUPIED, UNKNOWN, GridSpec

MODES = ("trinary", "scale", "raw")
# map_saver's pixel values: occupied black, free white, unknown grey.
PIXEL_OCCUPIED, PIXEL_FREE, PIXEL_UNKNOWN = 0, 254, 205


class MapFileError(ValueError):
    """A map YAML or image that cannot be used; the message names the file and field, expected and received."""


@dataclass(frozen=True)
class SavedMap:
    grid: np.ndarray  # int8 [row = y from the origin, column = x]: -1 / 0..100
    spec: GridSpec
    origin_yaw: float
    source: str


def save_map(
    base: str | os.PathLike,
    grid: np.ndarray,
    spec: GridSpec,
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    image_format: str = "pgm",
) -> tuple[Path, Path]:
    """Write base.pgm (or .png) and base.yaml as map_saver does; both are written to temporary names and renamed,
    so an interrupted save never leaves a half-written map under the final name. Returns (yaml, image)."""
    grid = np.asarray(grid)
    if grid.shape != (spec.height, spec.width):
        raise MapFileError(f"save_map: grid shape {grid.shape} does not match the map's {(spec.height, spec.width)}")
    base = Path(base)
    image_path, yaml_path = base.with_suffix("." + image_format), base.with_suffix(".yaml")
    pixels = np.full(grid.shape, PIXEL_UNKNOWN, dtype=np.uint8)
    pixels[(grid >= 0) & (grid <= free_thresh * 100)] = PIXEL_FREE
    pixels[grid >= occupied_thresh * 100] = PIXEL_OCCUPIED
    pixels = pixels[::-1]  # image row 0 is the top of the map
    ok, encoded = cv2.imencode("." + image_format, pixels)
    if not ok:
        raise MapFileError(f"save_map: OpenCV could not encode {image_path} as {image_format}")
    meta = {
        "image": image_path.name,
        "resolution": float(spec.resolution),
        "origin": [float(spec.origin_x), float(spec.origin_y), 0.0],
        "negate": 0,
        "occupied_thresh": occupied_thresh,
        "free_thresh": free_thresh,
    }
    _write_atomic(image_path, encoded.tobytes())
    _write_atomic(yaml_path, yaml.safe_dump(meta, sort_keys=False).encode())
    return yaml_path, image_path


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise MapFileError(f"save_map: cannot write {path}: {exc.strerror or exc}") from None


def load_map(yaml_path: str | os.PathLike) -> SavedMap:
    """Read a map_server YAML and its image into -1/0/100 values (trinary), 0..100 (scale) or the pixels (raw)."""
    yaml_path = Path(yaml_path)
    try:
        meta = yaml.safe_load(yaml_path.read_text())
    except OSError as exc:
        raise MapFileError(f"{yaml_path}: cannot read the map YAML: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise MapFileError(f"{yaml_path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except yaml.YAMLError as exc:
        raise MapFileError(f"{yaml_path}: not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(meta, dict):
        raise MapFileError(f"{yaml_path}: expected a mapping with image, resolution, origin, got {meta!r}")
    where = str(yaml_path)
    image = _field(meta, "image", where, str)
    resolution = _number(meta, "resolution", where)
    if not resolution > 0:
        raise MapFileError(f"{where}: field 'resolution': expected > 0 (m per cell), got {resolution}")
    origin = meta.get("origin")
    if (
        not isinstance(origin, list)
        or len(origin) != 3
        or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in origin)
    ):
        raise MapFileError(f"{where}: field 'origin': expected [x, y, yaw] of finite numbers, got {origin!r}")
    negate = meta.get("negate", 0)
    if negate not in (0, 1) or isinstance(negate, bool):
        raise MapFileError(f"{where}: field 'negate': expected 0 or 1, got {negate!r}")
    occupied = _number(meta, "occupied_thresh", where, 0.65)
    free = _number(meta, "free_thresh", where, 0.196)
    if not (0.0 <= free < occupied <= 1.0):
        raise MapFileError(
            f"{where}: fields 'free_thresh', 'occupied_thresh': expected 0 <= free < occupied <= 1, "
            f"got {free} and {occupied}"
        )
    mode = meta.get("mode", "trinary")
    if mode not in MODES:
        raise MapFileError(f"{where}: field 'mode': expected one of {MODES}, got {mode!r}")
    image_path = Path(image) if os.path.isabs(image) else yaml_path.parent / image
    pixels = cv2.imread(str(image_path), cv2.IMREAD_UNCHANGED) if image_path.is_file() else None
    if pixels is None:
        why = "no such file" if not image_path.exists() else "not an image OpenCV can read"
        raise MapFileError(f"{where}: field 'image': cannot read {image_path}: {why}")
    grid = _to_values(pixels, negate, occupied, free, mode)[::-1].copy()
    spec = GridSpec(float(origin[0]), float(origin[1]), resolution, grid.shape[1], grid.shape[0])
    return SavedMap(grid, spec, float(origin[2]), where)


def _to_values(pixels: np.ndarray, negate: int, occupied: float, free: float, mode: str) -> np.ndarray:
    """map_server's conversion: the mean of the colour channels (alpha ignored), p = (255 - v) / 255 unless negated."""
    if pixels.ndim == 3:
        channels = pixels.shape[2]
        pixels = pixels[:, :, : 3 if channels >= 3 else 1].mean(axis=2)
    value = pixels.astype(np.float64)
    if mode == "raw":
        return np.round(value).astype(np.uint8).view(np.int8)  # map_server stores the byte as it is
    p = value / 255.0 if negate else (255.0 - value) / 255.0
    out = np.full(p.shape, UNKNOWN, dtype=np.int8)
    out[p > occupied] = OCCUPIED
    out[p < free] = FREE
    if mode == "scale":
        between = (p >= free) & (p <= occupied)
        out[between] = np.round(99.0 * (p[between] - free) / (occupied - free)).astype(np.int8)
    return out


def _field(meta: dict, name: str, where: str, kind: type):
    if name not in meta:
        raise MapFileError(f"{where}: field '{name}' is missing")
    value = meta[name]
    if not isinstance(value, kind):
        raise MapFileError(f"{where}: field '{name}': expected {kind.__name__}, got {value!r}")
    return value


def _number(meta: dict, name: str, where: str, default: float | None = None) -> float:
    if name not in meta:
        if default is None:
            raise MapFileError(f"{where}: field '{name}' is missing")
        return default
    value = meta[name]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise MapFileError(f"{where}: field '{name}': expected a finite number, got {value!r}")
    return float(value)
