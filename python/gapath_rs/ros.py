"""ROS 2 messages without ROS: a plan written as ``nav_msgs/Path`` and maps read from (and written as)
``nav_msgs/OccupancyGrid``, in an MCAP file or a rosbag2 folder, with the pure-Python ``rosbags``
library (``pip install 'gapath_rs[ros]'``, Python 3.10+) and ``mcap`` for plain MCAP files.

Files: a path ending in ``.mcap`` is one MCAP file (profile ``ros2``, CDR messages with their
``ros2msg`` schemas, as ``ros2 bag record -s mcap`` writes each of its files, and as Foxglove opens
them); any other path is a rosbag2 folder (sqlite3 storage; ``storage="mcap"`` for MCAP inside it).
Reading takes either, and ROS 1 ``.bag`` files too.

Conventions: a ``Path``'s header carries ``stamp`` (seconds), each ``PoseStamped`` the time of its
pose, ``stamp + t`` (from the schedule where the plan has one); headings become quaternions about z.
An ``OccupancyGrid``'s row 0 is the bottom of the map, its origin the map's lower-left corner; a
rotated origin is refused, as the YAML loader refuses one.
"""

from __future__ import annotations

import functools
import math
import os
from pathlib import Path
from typing import Any, Iterator, List, Optional, Tuple, Union

import numpy as np

from . import costmap as _costmap
from . import maps as _maps
from . import poses as _poses
from ._check import real

PathLike = Union[str, "os.PathLike[str]"]

PATH_TYPE = "nav_msgs/msg/Path"
GRID_TYPE = "nav_msgs/msg/OccupancyGrid"

#: Tolerance on a map origin's rotation (radians): any more and the map is refused.
YAW_TOL = 1e-9


@functools.lru_cache(maxsize=None)
def _typestore() -> Any:
    """The ROS 2 message types, made once: a typestore compiles each type's codec on first use."""
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise ImportError(
            "ROS 2 files need the rosbags library: pip install 'gapath_rs[ros]' (Python 3.10+)"
        ) from None
    return get_typestore(Stores.ROS2_HUMBLE)


def _ns(stamp: Any, what: str = "stamp") -> int:
    """Seconds (a number >= 0) as integer nanoseconds."""
    s = real(stamp, what)
    if not 0 <= s < 2**63 / 1e9:
        raise ValueError(f"{what}: must be finite seconds >= 0, got {s!r}")
    whole = math.floor(s)  # apart: seconds since 1970 times 1e9 would round to 256 ns
    return int(whole) * 10**9 + int(round((s - whole) * 1e9))


def _poses_of(path: Any, step: Optional[float]) -> np.ndarray:
    """Poses (n, 4) of a PlanResult, SmoothPath, TimedPath or a poses array."""
    if hasattr(path, "poses") and callable(path.poses):
        return _poses.check_poses(path.poses(step), "path")
    if step is not None:
        raise ValueError("step: only for a plan or path, not for poses given as an array")
    return _poses.check_poses(path, "path")


def _header(ts: Any, ns: int, frame_id: str) -> Any:
    Time = ts.types["builtin_interfaces/msg/Time"]
    Header = ts.types["std_msgs/msg/Header"]
    return Header(stamp=Time(sec=ns // 10**9, nanosec=ns % 10**9), frame_id=frame_id)


def path_message(
    path: Any, frame_id: str = "map", stamp: float = 0.0, step: Optional[float] = None
) -> Any:
    """The ``nav_msgs/Path`` (a rosbags message object) of a plan: see ``write_path``."""
    ts = _typestore()
    if not isinstance(frame_id, str):
        raise TypeError(f"frame_id: expected a string, got {type(frame_id).__name__}")
    p = _poses_of(path, step)
    base = _ns(stamp)
    if p[0, 0] < 0:
        raise ValueError(f"path: its first pose is at t = {p[0, 0]} s, before the stamp")
    T = ts.types
    out = []
    for t, x, y, h in p.tolist():
        pose = T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
            orientation=T["geometry_msgs/msg/Quaternion"](
                x=0.0, y=0.0, z=math.sin(h / 2), w=math.cos(h / 2)
            ),
        )
        out.append(
            T["geometry_msgs/msg/PoseStamped"](
                header=_header(ts, base + int(round(t * 1e9)), frame_id), pose=pose
            )
        )
    return T[PATH_TYPE](header=_header(ts, base, frame_id), poses=out)


def grid_message(
    grid: Any,
    frame_id: str = "map",
    stamp: float = 0.0,
    costs: Optional[np.ndarray] = None,
) -> Any:
    """The ``nav_msgs/OccupancyGrid`` of an ``OccupancyMap`` (100 blocked, 0 free), or of a nav2
    cost grid ``costs`` on it (rows as ``grid.occupied``; published as nav2 publishes costmaps)."""
    ts = _typestore()
    if not (hasattr(grid, "occupied") and hasattr(grid, "bounds")):
        raise TypeError(f"grid: expected a gapath_rs.maps.OccupancyMap, got {type(grid).__name__}")
    occ = np.asarray(grid.occupied, dtype=bool)
    if costs is None:
        values = np.where(occ, 100, 0).astype(np.int8)
    else:
        c = np.asarray(costs)
        if c.shape != occ.shape:
            raise ValueError(f"costs: expected the map's shape {occ.shape}, got {c.shape}")
        values = _costmap.to_grid_values(c)
    # The message's row 0 is the bottom (the smallest y): a ROS-style map's last row.
    data = values if grid.y_down else values[::-1]
    h, w = occ.shape
    ns = _ns(stamp)
    T = ts.types
    info = T["nav_msgs/msg/MapMetaData"](
        map_load_time=_header(ts, ns, frame_id).stamp,
        resolution=float(grid.resolution),
        width=w,
        height=h,
        origin=T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=grid.bounds[0], y=grid.bounds[1], z=0.0),
            orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        ),
    )
    return T[GRID_TYPE](
        header=_header(ts, ns, frame_id),
        info=info,
        data=np.ascontiguousarray(data).reshape(-1).astype(np.int8),
    )


def _write(file: PathLike, topic: str, msgtype: str, msg: Any, ns: int, storage: str) -> None:
    """One message into an MCAP file (``.mcap``) or a new rosbag2 folder."""
    if not isinstance(topic, str) or not topic.startswith("/"):
        raise ValueError(f"topic: expected a name starting with '/', got {topic!r}")
    ts = _typestore()
    data = bytes(ts.serialize_cdr(msg, msgtype))
    p = os.fspath(file)
    if p.endswith(".mcap"):
        from mcap.writer import Writer as McapWriter

        msgdef, _ = ts.generate_msgdef(msgtype, ros_version=2)
        with open(p, "wb") as f:
            w = McapWriter(f)
            w.start(profile="ros2", library="gapath_rs")
            schema = w.register_schema(name=msgtype, encoding="ros2msg", data=msgdef.encode())
            channel = w.register_channel(topic=topic, message_encoding="cdr", schema_id=schema)
            w.add_message(channel_id=channel, log_time=ns, data=data, publish_time=ns)
            w.finish()
        return
    from rosbags.rosbag2 import StoragePlugin, Writer

    if storage not in ("sqlite3", "mcap"):
        raise ValueError(f"storage: expected 'sqlite3' or 'mcap', got {storage!r}")
    if os.path.exists(p):
        raise ValueError(f"{p}: exists; a rosbag2 folder is written new (remove it first)")
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    with Writer(p, version=9, storage_plugin=plugin) as bag:
        conn = bag.add_connection(topic, msgtype, typestore=ts)
        bag.write(conn, ns, data)


def write_path(
    file: PathLike,
    path: Any,
    frame_id: str = "map",
    stamp: float = 0.0,
    topic: str = "/plan",
    step: Optional[float] = None,
    storage: str = "sqlite3",
) -> None:
    """Write a plan as one ``nav_msgs/Path`` message on ``topic``, logged at ``stamp``.

    file: ``*.mcap`` (one MCAP file) or a rosbag2 folder to create (``storage`` 'sqlite3' or
    'mcap'). path: a ``PlanResult``, ``SmoothPath``, ``TimedPath`` or poses (n, 4) (t, x, y,
    heading). frame_id: the frame of every header. stamp: seconds (the Path's header and the log
    time); each pose is stamped ``stamp + t``. step: the longest gap between poses (world units;
    None: the vertices and piece ends only, see ``PlanResult.poses``)."""
    msg = path_message(path, frame_id, stamp, step)
    _write(file, topic, PATH_TYPE, msg, _ns(stamp), storage)


def write_occupancy_grid(
    file: PathLike,
    grid: Any,
    topic: str = "/map",
    frame_id: str = "map",
    stamp: float = 0.0,
    costs: Optional[np.ndarray] = None,
    storage: str = "sqlite3",
) -> None:
    """Write an ``OccupancyMap`` (or a nav2 cost grid ``costs`` on it, as nav2 publishes one) as a
    ``nav_msgs/OccupancyGrid`` on ``topic``; files as in ``write_path``."""
    msg = grid_message(grid, frame_id, stamp, costs)
    _write(file, topic, GRID_TYPE, msg, _ns(stamp), storage)


def _messages(file: PathLike, msgtype: str, topic: Optional[str]) -> Iterator[Tuple[str, Any]]:
    """(topic, message) of every ``msgtype`` message in a file, in log order; ValueError when
    ``topic`` is not there or is of another type, or when no topic is given and several match."""
    ts = _typestore()
    p = os.fspath(file)
    if not os.path.exists(p):
        raise ValueError(f"{p}: no such file or folder")
    if p.endswith(".mcap") and os.path.isfile(p):
        from mcap.exceptions import McapError
        from mcap.reader import make_reader

        found: List[Tuple[str, Any]] = []
        try:
            with open(p, "rb") as f:
                reader = make_reader(f)
                summary = reader.get_summary()
                names = _pick(p, types_of_mcap(summary), msgtype, topic)
                for schema, channel, message in reader.iter_messages(topics=names):
                    name = (
                        schema.name if schema is not None else types_of_mcap(summary)[channel.topic]
                    )
                    found.append((channel.topic, ts.deserialize_cdr(message.data, name)))
        except McapError as e:
            raise ValueError(f"{p}: not a readable MCAP file: {e}") from None
        yield from found
        return
    from rosbags.highlevel import AnyReader, AnyReaderError

    try:
        with AnyReader([Path(p)], default_typestore=ts) as bag:
            names = _pick(p, {c.topic: c.msgtype for c in bag.connections}, msgtype, topic)
            conns = [c for c in bag.connections if c.topic in names]
            for conn, _, raw in bag.messages(connections=conns):
                yield conn.topic, bag.deserialize(raw, conn.msgtype)
    except AnyReaderError as e:
        raise ValueError(f"{p}: not a readable bag: {e}") from None


def types_of_mcap(summary: Any) -> dict:
    """topic -> message type of an MCAP file's summary."""
    if summary is None:
        return {}
    return {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}


def _pick(p: str, types: dict, msgtype: str, topic: Optional[str]) -> List[str]:
    if topic is not None:
        if topic not in types:
            raise ValueError(f"{p}: no topic {topic!r} (it has {sorted(types) or 'none'})")
        if types[topic] != msgtype:
            raise ValueError(f"{p}: topic {topic!r} holds {types[topic]}, not {msgtype}")
        return [topic]
    match = sorted(t for t, m in types.items() if m == msgtype)
    if len(match) != 1:
        raise ValueError(
            f"{p}: {len(match)} topics of type {msgtype} ({match or 'none'}); name one with topic="
        )
    return match


def read_occupancy_grid(
    file: PathLike,
    topic: Optional[str] = None,
    costmap: bool = False,
    unknown_is_free: bool = False,
    index: int = -1,
) -> Any:
    """A map (``gapath_rs.maps.OccupancyMap``, metres) from a ``nav_msgs/OccupancyGrid`` in an MCAP
    file or a bag: the message ``index`` (default the last) on ``topic`` (default: the only
    OccupancyGrid topic). Values as map_server's (``maps.from_occupancy_grid``) or, with
    ``costmap=True``, a nav2 costmap as nav2 publishes one (``maps.from_costmap``: 99 and 100 are
    obstacles, 1..98 the inflation band, which gives the map's ``preferred_clearance``)."""
    p = os.fspath(file)
    found = list(_messages(p, GRID_TYPE, topic))
    msgs = [m for _, m in found]
    if not msgs:
        raise ValueError(f"{p}: no OccupancyGrid message on {topic or 'its grid topic'}")
    if not isinstance(index, int) or isinstance(index, bool) or not -len(msgs) <= index < len(msgs):
        raise ValueError(
            f"index: expected an integer in [{-len(msgs)}, {len(msgs)}), got {index!r}"
        )
    m = msgs[index]
    o = m.info.origin
    q = o.orientation
    yaw = 2 * math.atan2(q.z, q.w)
    if abs(q.x) > YAW_TOL or abs(q.y) > YAW_TOL or abs(math.remainder(yaw, 2 * math.pi)) > YAW_TOL:
        raise ValueError(
            f"{p}: origin: a rotated map (yaw {yaw}) is not supported; obstacles are axis-aligned"
        )
    w, h = int(m.info.width), int(m.info.height)
    data = np.asarray(m.data, dtype=np.int8)
    if data.size != w * h:
        raise ValueError(f"{p}: {data.size} cells for a {w} x {h} grid")
    values = data.reshape(h, w)
    origin = (float(o.position.x), float(o.position.y))
    name = f"{p}:{found[0][0]}"
    # The message holds a float32: its shortest decimal is the resolution that was written.
    res = float(str(np.float32(m.info.resolution)))
    if costmap:
        costs = _costmap.from_grid_values(values)
        return _maps.from_costmap(costs, res, origin, "bottom", unknown_is_free, name=name)
    return _maps.from_occupancy_grid(
        values, res, origin, "bottom", unknown_is_free=unknown_is_free, name=name
    )
