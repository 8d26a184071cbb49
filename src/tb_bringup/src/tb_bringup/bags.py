"""Training runs in ROS 1 bags, read and written with the pure-Python `rosbags` library (no ROS install needed).

Per-episode metrics live on `/dql/episode_metrics` (tb_msgs/EpisodeMetrics). A bag is decoded with the message
definitions it carries, so bags recorded with another version of the message still load: the fields the tables need
are checked by name. A bag without its index (a recording that was killed, a file cut short) is read record by
record up to where it ends, with a warning. A bag recorded with `--split` (BAG_0.bag, BAG_1.bag, ...) reads as one
under its own name. Messages are read one at a time (a bag of hours is never loaded whole).
"""

from __future__ import annotations

import bz2
import mmap
import re
import struct
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import lz4.frame
from rosbags.rosbag1 import Reader, ReaderError, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tb_common.paths import share

METRICS_TOPIC = "/dql/episode_metrics"
METRICS_TYPE = "tb_msgs/msg/EpisodeMetrics"


class BagError(ValueError):
    """A bag the analysis cannot use; the message names the bag, the topic or field, expected and received."""


class MissingTopicError(BagError):
    """The bag has no message on the topic asked for (an optional layer of a view may be absent)."""


@dataclass
class BagReport:
    path: str
    messages: int = 0
    warnings: list[str] = field(default_factory=list)


# --- reading -----------------------------------------------------------------------------------------------------
def bag_parts(path: str | Path) -> list[Path]:
    """The files a bag is: itself (BAG.active while `rosbag record -O BAG` still writes it), or what
    `rosbag record -O BAG --split` wrote (BAG_0.bag, BAG_1.bag, ..., the last maybe still .active), in order."""
    path = Path(path)
    if path.exists():
        return [path]
    active = path.with_name(path.name + ".active")
    if active.exists():
        return [active]
    pattern = re.compile(re.escape(path.stem) + r"_(\d+)\.bag(\.active)?")
    found = [(int(m[1]), p) for p in path.parent.glob(f"{path.stem}_*.bag*") if (m := pattern.fullmatch(p.name))]
    return [p for _, p in sorted(found)]


def read_topic(path: str | Path, topic: str, report: BagReport | None = None) -> Iterator[tuple[int, str, Any]]:
    """(time ns, message type, decoded message) of every message on `topic`, part after part of a split bag. The
    message's class is built from the bag's own definition, so its fields are known only at run time."""
    path = Path(path)
    report = report if report is not None else BagReport(str(path))
    parts = bag_parts(path)
    if not parts:
        raise BagError(f"{path}: no such bag")
    if len(parts) == 1:
        yield from _read_part(parts[0], topic, report)
        return
    missing = 0
    for part in parts:
        try:
            yield from _read_part(part, topic, report)
        except MissingTopicError:
            missing += 1  # a part recorded between two messages of a rare topic
    if missing == len(parts):
        raise MissingTopicError(f"{path}: no topic {topic} in any of its {len(parts)} parts")


def _read_part(path: Path, topic: str, report: BagReport) -> Iterator[tuple[int, str, Any]]:
    if not path.is_file():
        raise BagError(f"{path}: no such bag")
    typestore = get_typestore(Stores.ROS1_NOETIC)
    try:
        reader = Reader(path)
        reader.open()
    except (ReaderError, UnicodeDecodeError, ValueError, struct.error) as exc:  # rosbags on cut or foreign files
        report.warnings.append(f"{path}: not a complete bag ({exc}); reading the records that are there")
        yield from _scan(path, topic, typestore, report)
        return
    try:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:
            topics = sorted({c.topic for c in reader.connections})
            raise MissingTopicError(f"{path}: no topic {topic}; the bag has {topics}")
        for c in connections:
            _register(typestore, c.msgtype, c.msgdef.data, path)
        for connection, timestamp, raw in reader.messages(connections=connections):
            report.messages += 1
            yield timestamp, connection.msgtype, typestore.deserialize_ros1(raw, connection.msgtype)
    finally:
        reader.close()


def _register(typestore, msgtype: str, msgdef: str, path: Path) -> None:
    try:
        typestore.register(get_types_from_msg(msgdef, msgtype))
    except Exception as exc:  # rosbags raises several types for definitions it cannot parse
        raise BagError(f"{path}: cannot use the bag's definition of {msgtype}: {exc}") from None


def _scan(path: Path, topic: str, typestore, report: BagReport) -> Iterator[tuple[int, str, Any]]:
    """Read a ROS 1 (v2.0) bag record by record, without its index, until the file ends or is cut. The file is
    mapped, not read: only the records being decoded are in memory."""
    with path.open("rb") as f:
        if path.stat().st_size == 0:
            raise BagError(f"{path}: not a ROS 1 bag (no '#ROSBAG V2.0' magic)")
        with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as data:
            yield from _scan_records(path, data, topic, typestore, report)


def _scan_records(path: Path, data: Any, topic: str, typestore, report: BagReport) -> Iterator[tuple[int, str, Any]]:
    if not data[:13] == b"#ROSBAG V2.0\n":
        raise BagError(f"{path}: not a ROS 1 bag (no '#ROSBAG V2.0' magic)")
    connections: dict[int, tuple[str, str]] = {}
    wanted: set[int] = set()

    def records(buf: bytes, offset: int) -> Iterator[tuple[dict[str, bytes], bytes, bool]]:
        """Records from offset on; a record cut by the end of the file comes with what there is of its data
        (a chunk still being written when the recording died holds the last messages)."""
        while offset + 4 <= len(buf):
            (hlen,) = struct.unpack_from("<I", buf, offset)
            if offset + 4 + hlen + 4 > len(buf):
                return
            header = _fields(buf[offset + 4 : offset + 4 + hlen])
            (dlen,) = struct.unpack_from("<I", buf, offset + 4 + hlen)
            start = offset + 8 + hlen
            yield header, buf[start : start + dlen], start + dlen <= len(buf)
            offset = start + dlen

    def handle(header: dict[str, bytes], payload: bytes) -> Iterator[tuple[int, str, Any]]:
        op = header.get("op", b"\x00")[0]
        if op == 0x07:  # connection
            conn = struct.unpack("<I", header["conn"])[0]
            info = _fields(payload)
            msgtype = info["type"].decode()
            name = header["topic"].decode()
            connections[conn] = (name, msgtype)
            if name == topic and conn not in wanted:
                _register(typestore, _ros2_name(msgtype), info["message_definition"].decode(), path)
                wanted.add(conn)
        elif op == 0x02:  # message data
            conn = struct.unpack("<I", header["conn"])[0]
            if conn in wanted:
                sec, nsec = struct.unpack("<II", header["time"])
                msgtype = _ros2_name(connections[conn][1])
                report.messages += 1
                yield sec * 10**9 + nsec, msgtype, typestore.deserialize_ros1(payload, msgtype)

    offset = len(b"#ROSBAG V2.0\n")
    try:
        for header, payload, complete in records(data, offset):
            if header.get("op", b"\x00")[0] == 0x05:  # chunk
                compression = header.get("compression", b"none").decode()
                if compression == "bz2" and complete:
                    payload = bz2.decompress(payload)
                elif compression == "lz4" and complete:
                    payload = lz4.frame.decompress(payload)
                elif compression != "none":
                    report.warnings.append(f"{path}: a {compression} chunk cannot be read without the index; skipped")
                    continue
                for inner_header, inner_payload, inner_complete in records(payload, 0):
                    if inner_complete:
                        yield from handle(inner_header, inner_payload)
            elif complete:
                yield from handle(header, payload)
    except BagError:
        raise
    except (KeyError, IndexError, ValueError, UnicodeDecodeError, struct.error, OSError) as exc:
        # a damaged record: what came before it stands, nothing after it can be trusted
        report.warnings.append(f"{path}: a damaged record ({type(exc).__name__}: {exc}); stopped reading there")
    if not wanted:
        raise MissingTopicError(f"{path}: no topic {topic} in the records that are there")


def _fields(buf: bytes) -> dict[str, bytes]:
    out, offset = {}, 0
    while offset + 4 <= len(buf):
        (n,) = struct.unpack_from("<I", buf, offset)
        name, _, value = buf[offset + 4 : offset + 4 + n].partition(b"=")
        out[name.decode()] = value
        offset += 4 + n
    return out


def _ros2_name(msgtype: str) -> str:
    """rosbags names ROS 1 types pkg/msg/Name."""
    pkg, _, name = msgtype.partition("/")
    return msgtype if "/msg/" in msgtype else f"{pkg}/msg/{name}"


def read_episodes(
    path: str | Path, fields: list[str], topic: str = METRICS_TOPIC, defaults: Mapping[str, Any] | None = None
) -> tuple[list[dict], BagReport]:
    """The per-episode rows of a bag, with the columns `fields` (the trainer's metrics CSV columns). A field in
    `defaults` that the bag's message lacks (recorded before the field existed) reads as its default, with a
    warning; any other missing field is an error naming it."""
    report = BagReport(str(path))
    defaults = defaults or {}
    rows: list[dict] = []
    defaulted: list[str] = []
    for _, msgtype, msg in read_topic(path, topic, report):
        absent = [f for f in fields if not hasattr(msg, f)]
        missing = [f for f in absent if f not in defaults]
        if missing:
            raise BagError(
                f"{path}: topic {topic}: {msgtype} lacks field(s) {missing}; expected tb_msgs/EpisodeMetrics with "
                f"{fields}"
            )
        if absent and absent != defaulted:
            defaulted = absent
            report.warnings.append(
                f"{path}: topic {topic}: {msgtype} has no field(s) {absent} (recorded before they existed); "
                f"read as {[defaults[f] for f in absent]}"
            )
        rows.append({f: defaults[f] if f in absent else getattr(msg, f) for f in fields})
    return rows, report


# --- writing -----------------------------------------------------------------------------------------------------
def tb_typestore():
    """ROS 1 Noetic's types plus every tb_msgs message, from the workspace's .msg files."""
    typestore = get_typestore(Stores.ROS1_NOETIC)
    types = {}
    for path in sorted(share("tb_msgs", "msg").glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(), f"tb_msgs/msg/{path.stem}"))
    typestore.register(types)
    return typestore


def write_episodes(
    path: str | Path, rows: list[dict], stamps_ns: list[int] | None = None, lz4: bool = False, chunk: int = 0
) -> Path:
    """A bag with one tb_msgs/EpisodeMetrics per row on /dql/episode_metrics, as the ROS node publishes them
    (with `lz4`, compressed as `rosbag record --lz4`; `chunk`: chunk size threshold in bytes, 0: rosbags')."""
    path = Path(path)
    if path.exists():
        path.unlink()  # rosbags refuses to overwrite
    typestore = tb_typestore()
    cls = typestore.types[METRICS_TYPE]
    header_cls = typestore.types["std_msgs/msg/Header"]
    time_cls = typestore.types["builtin_interfaces/msg/Time"]
    names = [f for f in cls.__dataclass_fields__ if f != "header" and not f.startswith("__")]
    writer = Writer(path)
    if lz4:
        writer.set_compression(Writer.CompressionFormat.LZ4)
    if chunk:
        writer.chunk_threshold = chunk
    with writer:
        connection = writer.add_connection(METRICS_TOPIC, METRICS_TYPE, typestore=typestore)
        for k, row in enumerate(rows):
            t = stamps_ns[k] if stamps_ns else (k + 1) * 10**9
            header = header_cls(seq=k, stamp=time_cls(sec=t // 10**9, nanosec=t % 10**9), frame_id="")
            values = {n: _typed(cls, n, row.get(n)) for n in names}
            msg = cls(header=header, **values)
            writer.write(connection, t, typestore.serialize_ros1(msg, METRICS_TYPE))
    return path


def _typed(cls, name: str, value):
    kind = cls.__dataclass_fields__[name].type
    if value is None:
        return "" if kind == "str" else 0
    if kind == "bool":
        return value in (True, 1, "True", "true", 1.0)
    if kind == "str":
        return str(value)
    if kind == "float":
        return float(value)
    return int(float(value))
