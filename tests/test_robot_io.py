"""The robot's side: maps from numpy arrays, nav2 costmaps and OccupancyGrid messages in; time-stamped
poses, CSV, JSON and nav_msgs/Path (MCAP files, rosbag2 folders) out.

Judges: poses by closed forms and shapely (every row on the path, the gaps, the times, the headings
against the positions), a schedule by interpolating its own times, costmaps by nav2's rule computed
here by brute force, messages read back by libraries that share no code with the writer
(``mcap_ros2``'s own decoder for MCAP files, ``rosbags``' reader for bags), maps against the YAML
loader.
"""

import json
import math
from pathlib import Path

import gapath_rs
import numpy as np
import pytest
import shapely
from gapath_rs import costmap, maps, poses
from hypothesis import given
from hypothesis import strategies as st
from scenes import EXAMPLES
from scenes import run_cli as run

ros = pytest.importorskip("gapath_rs.ros")
pytest.importorskip("rosbags")
mcap_ros2_reader = pytest.importorskip("mcap_ros2.reader")


def _wrap(a):
    return math.remainder(a, 2 * math.pi)


def _depot():
    return maps.load_ros_map(EXAMPLES / "depot.yaml")


# --- poses ---------------------------------------------------------------------------------------

coords = st.floats(-10, 10, allow_nan=False).map(lambda v: round(v, 3))
polylines = st.lists(st.tuples(coords, coords), min_size=2, max_size=7)


def _judge_rows(rows, scale=10.0):
    """Distinct consecutive rows, times never going back, headings in (-pi, pi]."""
    assert rows.ndim == 2 and rows.shape[1] == 4 and len(rows) >= 1
    assert np.all(np.isfinite(rows))
    assert np.all(np.any(np.diff(rows, axis=0) != 0, axis=1)), "a row repeats the one before"
    assert np.all(np.diff(rows[:, 0]) >= -1e-12)
    assert np.all((rows[:, 3] > -math.pi) & (rows[:, 3] <= math.pi))


@given(
    polylines,
    st.one_of(st.none(), st.floats(0.05, 3)),
    st.floats(0.1, 5),
    st.one_of(st.just(math.inf), st.floats(0.1, 5)),
)
def test_polyline_poses_lie_on_the_path_at_the_speed_and_turn_rate(pts, step, speed, rate):
    path = np.array(pts, dtype=float)
    rows = poses.of_polyline(path, step, speed, rate, t0=2.0)
    _judge_rows(rows)
    legs = [(a, b) for a, b in zip(path[:-1], path[1:]) if np.any(a != b)]
    if not legs:
        assert rows.tolist() == [[2.0, path[0, 0], path[0, 1], 0.0]]
        return
    line = shapely.LineString(path)
    assert max(line.distance(shapely.Point(x, y)) for x, y in rows[:, 1:3]) < 1e-9
    assert rows[0, 1:3].tolist() == path[0].tolist() and rows[-1, 1:3].tolist() == path[-1].tolist()
    # Closed form of the arrival: every leg at the speed, every turn at the rate.
    length = sum(math.dist(a, b) for a, b in legs)
    heads = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in legs]
    turning = sum(abs(_wrap(h1 - h0)) for h0, h1 in zip(heads, heads[1:]))
    expect = 2.0 + length / speed + (0.0 if math.isinf(rate) else turning / rate)
    assert rows[-1, 0] == pytest.approx(expect, rel=1e-12, abs=1e-12)
    d = np.diff(rows, axis=0)
    moved = np.hypot(d[:, 1], d[:, 2])
    if step is not None:
        assert moved.max() <= step * (1 + 1e-9)
    go = moved > 0
    # Moving: at the speed, heading where the robot goes; still: turning at the rate.
    assert np.allclose(moved[go], d[go, 0] * speed, rtol=1e-9, atol=1e-12)
    along = np.arctan2(d[go, 2], d[go, 1])
    assert np.all(np.abs(np.remainder(rows[:-1][go, 3] - along + np.pi, 2 * np.pi) - np.pi) < 1e-9)
    spin = ~go
    if not math.isinf(rate) and spin.any():
        turned = np.abs(np.remainder(d[spin, 3] + np.pi, 2 * np.pi) - np.pi)
        assert np.allclose(turned, d[spin, 0] * rate, rtol=1e-9, atol=1e-12)


def _arc_distance(p, piece):
    """Closed-form distance from p to one piece."""
    if piece[0] == "line":
        return shapely.LineString([piece[1], piece[2]]).distance(shapely.Point(p))
    (cx, cy), r, a0, sw = piece[1:]
    a = math.atan2(p[1] - cy, p[0] - cx)
    off = (a - a0) % (2 * math.pi) if sw >= 0 else (a0 - a) % (2 * math.pi)
    if off <= abs(sw) + 1e-12:
        return abs(math.hypot(p[0] - cx, p[1] - cy) - r)
    ends = [(cx + r * math.cos(t), cy + r * math.sin(t)) for t in (a0, a0 + sw)]
    return min(math.dist(p, e) for e in ends)


@given(
    st.lists(st.tuples(st.floats(1.0, 3.0), st.floats(-1.2, 1.2)), min_size=1, max_size=5),
    st.floats(0.02, 0.5),
    st.one_of(st.none(), st.floats(-3, 3)),
)
def test_drivable_poses_follow_the_pieces_to_the_goal_pose(legs, step, goal_heading):
    pts, h, p = [(0.0, 0.0)], 0.0, np.zeros(2)
    for length, turn in legs:
        h += turn
        p = p + length * np.array([math.cos(h), math.sin(h)])
        pts.append(tuple(p))
    xs, ys = zip(*pts)
    sc = gapath_rs.Scenario(
        bounds=(min(xs) - 20, min(ys) - 20, max(xs) + 20, max(ys) + 20),
        start=pts[0],
        goal=pts[-1],
        obstacles=(),
    )
    sp = gapath_rs.smooth(sc, pts, 0.3, goal_heading=goal_heading)
    rows = sp.poses(step, speed=2.0)
    _judge_rows(rows)
    assert max(min(_arc_distance(q, pc) for pc in sp.pieces) for q in rows[:, 1:3]) < 1e-9
    assert rows[-1, 1:3] == pytest.approx(pts[-1], abs=1e-9)
    assert rows[-1, 0] * 2.0 == pytest.approx(sp.length, rel=1e-9)
    if goal_heading is not None and sp.drivable:
        assert abs(_wrap(rows[-1, 3] - goal_heading)) < 1e-9
    d = np.diff(rows, axis=0)
    chord = np.hypot(d[:, 1], d[:, 2])
    assert chord.max() <= step * (1 + 1e-9)
    if sp.drivable:
        # G1 and no repeated position: finite differences of positions never divide by zero, and
        # the heading is that of the chord to within the arc's turn over one step.
        assert chord.min() > 0
        along = np.arctan2(d[:, 2], d[:, 1])
        tol = step / 0.3 + 1e-9
        assert np.all(np.abs(np.remainder(rows[:-1, 3] - along + np.pi, 2 * np.pi) - np.pi) <= tol)
        assert np.all(chord <= d[:, 0] * 2.0 * (1 + 1e-9))


def _schedule_judge(tp, rows):
    """Position at each row's time, interpolated from the schedule's own times (waits flat)."""
    times = np.column_stack([tp.arrive, tp.depart]).reshape(-1)
    xs = np.repeat(tp.path[:, 0], 2)
    ys = np.repeat(tp.path[:, 1], 2)
    for t, x, y, _ in rows:
        assert x == pytest.approx(np.interp(t, times, xs), abs=1e-9)
        assert y == pytest.approx(np.interp(t, times, ys), abs=1e-9)


def test_a_schedule_gives_its_waits_as_rows_at_one_place():
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    tp = gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0)
    assert tp is not None and tp.waits.max() > 0
    for step in (None, 1.0):
        rows = tp.poses(step)
        _judge_rows(rows)
        _schedule_judge(tp, rows)
        assert rows[-1, 0] == tp.arrival and rows[-1, 1:3].tolist() == tp.path[-1].tolist()
        still = np.all(np.diff(rows[:, 1:3], axis=0) == 0, axis=1) & (np.diff(rows[:, 0]) > 0)
        assert still.sum() >= int(np.count_nonzero(tp.waits > 0))
    # A hand-made schedule: a wait at the start and a turn after a wait.
    tp2 = gapath_rs.TimedPath(
        path=np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]]),
        arrive=np.array([0.0, 2.0, 5.0]),
        depart=np.array([1.0, 3.0, 5.0]),
        speed=1.0,
    )
    rows = tp2.poses(0.5)
    _judge_rows(rows)
    _schedule_judge(tp2, rows)
    assert rows[:2, 0].tolist() == [0.0, 1.0] and rows[0, 3] == 0.0
    assert [r[0] for r in rows if r[1] == 1.0 and r[2] == 0.0] == [2.0, 3.0]


def test_plan_result_poses_follow_the_schedule_the_smooth_path_or_the_polyline(paper_example):
    r = gapath_rs.plan(paper_example, seed=1)
    rows = r.poses()
    assert rows[-1, 0] == pytest.approx(r.travel_time, rel=1e-12)
    assert rows[:, 1:3].tolist()[0] == r.path[0].tolist()
    d = gapath_rs.plan(paper_example, method="ours", seed=1, min_turn_radius=2.0)
    assert d.smooth is not None
    assert np.array_equal(d.poses(0.5), d.smooth.poses(0.5, d.config.max_speed))
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    t = gapath_rs.plan(sc, method="ours", seed=0, timed=True)
    assert t.schedule is not None
    assert np.array_equal(t.poses(1.0), t.schedule.poses(1.0))
    one = gapath_rs.plan(paper_example.replace(goal=paper_example.start))
    assert one.poses(0.1).shape == (1, 4)


def test_poses_refuse_bad_steps_and_too_many_rows():
    path = np.array([[0.0, 0.0], [1e6, 0.0]])
    for bad, err in (
        (0.0, ValueError),
        (-1.0, ValueError),
        (math.nan, ValueError),
        ("1", TypeError),
    ):
        with pytest.raises(err, match="step"):
            poses.of_polyline(path, bad)
    with pytest.raises(ValueError, match="step: would make"):
        poses.of_polyline(path, 1e-6)
    with pytest.raises(ValueError, match="speed"):
        poses.of_polyline(path, 1.0, speed=0.0)
    with pytest.raises(ValueError, match="schedule"):
        gapath_rs.TimedPath(path, np.array([0.0, 1.0]), np.array([2.0, 1.0]), 1.0).poses()


def test_csv_and_json_round_trip_bit_for_bit(tmp_path, paper_example):
    rows = gapath_rs.plan(paper_example, method="ours", seed=2, min_turn_radius=2.0).poses(0.3)
    poses.to_csv(rows, tmp_path / "p.csv")
    assert np.array_equal(poses.read_csv(tmp_path / "p.csv"), rows)
    assert (tmp_path / "p.csv").read_text().splitlines()[0] == "t,x,y,heading"
    poses.to_json(rows, tmp_path / "p.json", frame_id="map")
    assert np.array_equal(poses.read_json(tmp_path / "p.json"), rows)
    assert json.loads((tmp_path / "p.json").read_text())["frame_id"] == "map"
    with pytest.raises(ValueError, match="shape"):
        poses.to_csv(rows[:, :3])


# --- maps from arrays ----------------------------------------------------------------------------


def test_arrays_place_cells_as_the_yaml_loader_does():
    m = _depot()
    x0, y0 = m.bounds[:2]
    top = maps.from_array(m.occupied, m.resolution, (x0, y0))
    bottom = maps.from_array(m.occupied[::-1], m.resolution, (x0, y0), first_row="bottom")
    for a in (top, bottom):
        assert a.bounds == m.bounds and a.obstacles == m.obstacles
        assert np.array_equal(a.occupied, m.occupied)
    # OccupancyGrid values of the same map (row 0 the bottom), read with map_server's thresholds.
    values = np.where(m.occupied, 100, 0)[::-1]
    g = maps.from_occupancy_grid(values, m.resolution, (x0, y0))
    assert g.obstacles == m.obstacles
    a, b = (1.0, 1.0), (28.0, 14.0)
    assert np.array_equal(g.shortest_path(a, b), m.shortest_path(a, b))
    # A cell in the file's first row (the top) is at the top of the world box.
    r, c = np.argwhere(m.occupied)[0]
    box = top.cell_box(r, c, r + 1, c + 1)
    assert box.max[1] == pytest.approx(m.bounds[3] - r * m.resolution)


def test_arrays_refuse_what_they_cannot_read():
    with pytest.raises(TypeError, match="2-D array"):
        maps.from_array("grid")
    with pytest.raises(ValueError, match="shape"):
        maps.from_array(np.zeros(5, bool))
    with pytest.raises(ValueError, match="from_costmap"):
        maps.from_array(np.full((3, 3), 7))
    with pytest.raises(ValueError, match="first_row"):
        maps.from_array(np.zeros((3, 3), bool), first_row="left")
    with pytest.raises(ValueError, match="resolution"):
        maps.from_array(np.zeros((3, 3), bool), resolution=0.0)
    with pytest.raises(ValueError, match="0..255"):
        maps.from_costmap(np.full((3, 3), 300), 0.1)
    with pytest.raises(ValueError, match="-1..100"):
        maps.from_occupancy_grid(np.full((3, 3), 101), 0.1)
    with pytest.raises(ValueError, match="origin"):
        maps.from_array(np.zeros((3, 3), bool), origin=(0.0,))


# --- costmaps ------------------------------------------------------------------------------------


def _nav2_costs(occ, res, r, big_r, k):
    """nav2's inflation by brute force: distances between cell centres, out to ceil(R/res) cells."""
    ys, xs = np.nonzero(occ)
    cells = math.ceil(big_r / res)
    out = np.zeros(occ.shape, np.uint8)
    for i in range(occ.shape[0]):
        for j in range(occ.shape[1]):
            d = float(np.sqrt(((ys - i) ** 2 + (xs - j) ** 2).min()))
            if d == 0:
                out[i, j] = 254
            elif d * res <= r:
                out[i, j] = 253
            elif d <= cells:
                out[i, j] = int(252 * math.exp(-k * (d * res - r)))
    return out


def _fixture_map():
    occ = np.zeros((41, 53), bool)
    occ[20, 26] = True  # a post
    occ[5:8, 3:40] = True  # a wall
    return maps.from_array(occ, 0.1, (-2.0, 1.0))


def test_inflation_is_nav2s_rule():
    m = _fixture_map()
    # 0.75 m is 7.5 cells: nav2 inflates out to 8.
    got = m.to_costmap(0.3, 0.75, 3.0)
    assert np.array_equal(got, _nav2_costs(m.occupied, 0.1, 0.3, 0.75, 3.0))
    d = costmap.cell_distances(m.occupied, 6)
    ys, xs = np.nonzero(m.occupied)
    for i, j in [(0, 0), (20, 20), (40, 52), (12, 30)]:
        truth = float(np.sqrt(((ys - i) ** 2 + (xs - j) ** 2).min()))
        assert d[i, j] == (truth if truth <= 6 else math.inf)


def test_a_costmap_reads_as_obstacles_and_a_preferred_clearance():
    m = _fixture_map()
    costs = m.to_costmap(0.3, 0.8)
    cm = maps.from_costmap(costs, 0.1, (-2.0, 1.0))
    assert np.array_equal(cm.occupied, costs >= 253)
    reach = math.ceil(0.8 / 0.1) * 0.1
    assert abs(cm.preferred_clearance - (reach - 0.3)) <= 0.1
    ws = gapath_rs.Workspace(cm)
    assert ws.config.preferred_clearance == cm.preferred_clearance
    assert gapath_rs.Workspace(cm, preferred_clearance=0.0).config.preferred_clearance == 0.0
    assert gapath_rs.Workspace(cm, config=gapath_rs.Config()).config.preferred_clearance == 0.0
    given_pc = maps.from_costmap(costs, 0.1, (-2.0, 1.0), preferred_clearance=0.5)
    assert given_pc.preferred_clearance == 0.5
    unknown = costs.copy()
    unknown[0, 0] = 255
    assert maps.from_costmap(unknown, 0.1).occupied[0, 0]
    assert not maps.from_costmap(unknown, 0.1, unknown_is_free=True).occupied[0, 0]


def test_grid_values_translate_as_nav2_publishes_them():
    c = np.arange(256, dtype=np.uint8)
    v = costmap.to_grid_values(c)
    assert (v[0], v[253], v[254], v[255]) == (0, 99, 100, -1)
    assert v[1] == 1 and v[252] == 98 and np.all(np.diff(v[1:253].astype(int)) >= 0)
    back = costmap.from_grid_values(v)
    assert np.array_equal(costmap.to_grid_values(back), v)
    assert np.array_equal(back >= 253, c >= 253) and np.array_equal(back == 0, c == 0)


# --- ROS 2 files ---------------------------------------------------------------------------------


def _mcap_messages(path):
    return list(mcap_ros2_reader.read_ros2_messages(str(path)))


def _bag_messages(path):
    from rosbags.highlevel import AnyReader

    with AnyReader([Path(path)]) as reader:
        return [(c.topic, t, reader.deserialize(raw, c.msgtype)) for c, t, raw in reader.messages()]


def _judge_path_message(msg, rows, frame, stamp_ns):
    assert msg.header.frame_id == frame
    assert msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec == stamp_ns
    assert len(msg.poses) == len(rows)
    for ps, (t, x, y, h) in zip(msg.poses, rows):
        assert ps.header.frame_id == frame
        ns = ps.header.stamp.sec * 10**9 + ps.header.stamp.nanosec
        assert abs(ns - (stamp_ns + round(t * 1e9))) <= 1
        assert (ps.pose.position.x, ps.pose.position.y, ps.pose.position.z) == (x, y, 0.0)
        q = ps.pose.orientation
        assert (q.x, q.y) == (0.0, 0.0)
        assert abs(_wrap(2 * math.atan2(q.z, q.w) - h)) < 1e-12
        assert q.z**2 + q.w**2 == pytest.approx(1.0, abs=1e-15)


def test_a_path_round_trips_through_mcap_and_bags(tmp_path, paper_example):
    sc = gapath_rs.load_scenario(EXAMPLES / "crossing.json")
    timed = gapath_rs.time_path(sc, [sc.start, sc.goal], 10.0)
    assert timed is not None and timed.waits.max() > 0
    r = gapath_rs.plan(paper_example, method="ours", seed=0, min_turn_radius=3.0)
    rows = r.poses(2.0)
    assert np.ptp(rows[:, 3]) > 0.2  # it turns: the quaternions are not all one
    ros.write_path(tmp_path / "timed.mcap", timed, stamp=3.0, step=2.0)
    (got,) = _mcap_messages(tmp_path / "timed.mcap")
    _judge_path_message(got.ros_msg, timed.poses(2.0), "map", 3 * 10**9)
    stamp = 1_700_000_000.25
    ros.write_path(tmp_path / "p.mcap", r, frame_id="odom", stamp=stamp, step=2.0)
    (got,) = _mcap_messages(tmp_path / "p.mcap")
    assert got.channel.topic == "/plan" and got.schema.name == "nav_msgs/msg/Path"
    assert got.log_time_ns == 1_700_000_000_250_000_000
    _judge_path_message(got.ros_msg, rows, "odom", got.log_time_ns)
    for storage in ("sqlite3", "mcap"):
        folder = tmp_path / f"bag_{storage}"
        ros.write_path(folder, rows, stamp=stamp, topic="/robot/plan", storage=storage)
        ((topic, t, msg),) = _bag_messages(folder)
        assert topic == "/robot/plan" and t == 1_700_000_000_250_000_000
        _judge_path_message(msg, rows, "map", t)
    with pytest.raises(ValueError, match="exists"):
        ros.write_path(tmp_path / "bag_sqlite3", rows)
    with pytest.raises(ValueError, match="stamp"):
        ros.write_path(tmp_path / "x.mcap", rows, stamp=-1.0)
    with pytest.raises(TypeError, match="frame_id"):
        ros.write_path(tmp_path / "x.mcap", rows, frame_id=3)
    with pytest.raises(ValueError, match="topic"):
        ros.write_path(tmp_path / "x.mcap", rows, topic="plan")


def test_a_map_round_trips_through_mcap_and_bags(tmp_path):
    m = _depot()
    ros.write_occupancy_grid(tmp_path / "m.mcap", m, stamp=5.0)
    (got,) = _mcap_messages(tmp_path / "m.mcap")
    info = got.ros_msg.info
    assert (info.width, info.height) == (m.occupied.shape[1], m.occupied.shape[0])
    assert (info.origin.position.x, info.origin.position.y) == m.bounds[:2]
    data = np.asarray(got.ros_msg.data, dtype=np.int8).reshape(info.height, info.width)
    # Row 0 of the message is the bottom of the map: the image's last row.
    assert np.array_equal(data == 100, m.occupied[::-1])
    back = ros.read_occupancy_grid(tmp_path / "m.mcap")
    assert back.bounds == m.bounds and back.resolution == m.resolution
    assert back.obstacles == m.obstacles
    a, b = (1.0, 1.0), (28.0, 14.0)
    assert np.array_equal(back.shortest_path(a, b), m.shortest_path(a, b))
    # A MovingAI map (rows growing downwards) keeps its world geometry.
    arena = maps.load_movingai_map(EXAMPLES / "arena.map")
    ros.write_occupancy_grid(tmp_path / "arena", arena)
    a2 = ros.read_occupancy_grid(tmp_path / "arena")
    assert sorted(o.min + o.max for o in a2.obstacles) == sorted(
        o.min + o.max for o in arena.obstacles
    )
    for p, q in [((3.5, 3.5), (45.5, 40.5)), ((10.0, 4.0), (30.0, 44.0))]:
        la, lb = (np.hypot(*np.diff(x.shortest_path(p, q), axis=0).T).sum() for x in (a2, arena))
        assert la == pytest.approx(lb, rel=1e-12)


def test_a_costmap_round_trips_with_the_same_cells_and_plan(tmp_path):
    m = _depot()
    costs = m.to_costmap(0.2, 0.6)
    direct = maps.from_costmap(costs, m.resolution, m.bounds[:2])
    ros.write_occupancy_grid(tmp_path / "c", m, topic="/costmap", costs=costs)
    ros.write_occupancy_grid(tmp_path / "c.mcap", m, topic="/costmap", costs=costs)
    for f in (tmp_path / "c", tmp_path / "c.mcap"):
        back = ros.read_occupancy_grid(f, "/costmap", costmap=True)
        assert np.array_equal(back.occupied, direct.occupied)
        assert back.preferred_clearance == direct.preferred_clearance
        assert back.obstacles == direct.obstacles
        plans = [
            gapath_rs.Workspace(x).plan((1.0, 1.0), (28.0, 14.0), method="ours", seed=3)
            for x in (back, direct)
        ]
        assert np.array_equal(plans[0].path, plans[1].path)
        assert plans[0].config.preferred_clearance == direct.preferred_clearance > 0


def test_reading_refuses_rotated_maps_and_missing_topics(tmp_path):
    m = _depot()
    msg = ros.grid_message(m)
    yaw = 0.3
    msg.info.origin.orientation.z, msg.info.origin.orientation.w = (
        math.sin(yaw / 2),
        math.cos(yaw / 2),
    )
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_HUMBLE)
    with Writer(tmp_path / "rot", version=9) as w:
        c = w.add_connection("/map", ros.GRID_TYPE, typestore=ts)
        w.write(c, 0, ts.serialize_cdr(msg, ros.GRID_TYPE))
        c2 = w.add_connection("/map2", ros.GRID_TYPE, typestore=ts)
        w.write(c2, 1, ts.serialize_cdr(ros.grid_message(m), ros.GRID_TYPE))
    with pytest.raises(ValueError, match="rotated"):
        ros.read_occupancy_grid(tmp_path / "rot", "/map")
    with pytest.raises(ValueError, match="2 topics"):
        ros.read_occupancy_grid(tmp_path / "rot")
    with pytest.raises(ValueError, match="no topic '/nope'"):
        ros.read_occupancy_grid(tmp_path / "rot", "/nope")
    ros.write_path(tmp_path / "p.mcap", np.array([[0.0, 0.0, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="holds nav_msgs/msg/Path"):
        ros.read_occupancy_grid(tmp_path / "p.mcap", "/plan")
    (tmp_path / "junk.mcap").write_bytes(b"not an mcap file")
    with pytest.raises(ValueError, match="junk.mcap"):
        ros.read_occupancy_grid(tmp_path / "junk.mcap")
    with pytest.raises(ValueError, match="no such file"):
        ros.read_occupancy_grid(tmp_path / "none.mcap")


# --- the command line ----------------------------------------------------------------------------


def test_cli_writes_poses_and_paths_and_reads_bags(tmp_path):
    depot = str(EXAMPLES / "depot.yaml")
    ends = ["--start", "1", "1", "--goal", "28", "14"]
    p = run("plan", "--map", depot, *ends, "--method", "ours", "--out", str(tmp_path / "p.csv"))
    assert p.returncode == 0, p.stderr
    rows = poses.read_csv(tmp_path / "p.csv")
    assert np.hypot(*np.diff(rows[:, 1:3], axis=0).T).max() <= 0.05 * (1 + 1e-9)  # one per cell
    p = run("plan", "--map", depot, *ends, "--out", str(tmp_path / "p.json"), "--out-step", "0.5")
    assert p.returncode == 0, p.stderr
    assert json.loads((tmp_path / "p.json").read_text())["unit"] == "m"
    m = _depot()
    ros.write_occupancy_grid(
        tmp_path / "maps.mcap", m, topic="/costmap", costs=m.to_costmap(0.2, 0.6)
    )
    out = tmp_path / "plan.mcap"
    p = run(
        "plan", "--map", f"{tmp_path / 'maps.mcap'}:/costmap", "--costmap", *ends, "--out", str(out)
    )
    assert p.returncode == 0, p.stderr
    assert "maps.mcap:/costmap" in p.stdout
    (msg,) = _mcap_messages(out)
    assert msg.ros_msg.poses[-1].pose.position.x == 28.0
    np.save(tmp_path / "grid.npy", m.occupied)
    p = run("plan", "--map", str(tmp_path / "grid.npy"), "--resolution", "0.05", *ends)
    assert p.returncode == 0, p.stderr
    p = run("plan", "--map", str(tmp_path / "grid.npy"), *ends)
    assert p.returncode == 2 and "--resolution" in p.stderr
    p = run("plan", "--map", depot, "--costmap", *ends)
    assert p.returncode == 2 and "--costmap" in p.stderr
    p = run("plan", "--map", f"{tmp_path / 'maps.mcap'}:/nope", *ends)
    assert p.returncode == 2 and "no topic '/nope'" in p.stderr
