"""A workspace prepared once and queried many times: ``Workspace(scenario_or_map)`` builds the
environment (obstacles, broad phase, corners, blobs) on creation; ``roadmap_path``, ``plan`` and
``plan_many`` then answer start/goal queries on it without rebuilding anything. Thread-safe: the
environment is immutable, and the core releases the GIL while it plans."""

from __future__ import annotations

from typing import Any, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from .backends import CORE, Backend, check_backend
from .config import Config
from .planner import plan, plan_many, roadmap_path
from .result import PlanResult
from .scenario import Scenario, check_scenario

Point = Tuple[float, float]


class Workspace:
    """A scenario, or an occupancy map (``gapath_rs.maps.OccupancyMap``, with ``robot_radius`` in map
    units), prepared for many queries.

    config / overrides: the options every query starts from (a query may override them; a new
    ``safety_margin`` or ``preferred_clearance`` prepares, once, the environment it needs). On a
    map, ``preferred_clearance`` defaults to what the map asks for (a costmap's inflation band,
    else ``maps.INFLATION_PER_RADIUS`` robot radii) unless ``config`` is a ``Config`` or names it.
    backend: ``gapath_rs.backends.CORE`` (default) or ``REFERENCE``.
    """

    def __init__(
        self,
        source: Any,
        robot_radius: Optional[float] = None,
        config: Optional[Union[Config, Mapping[str, Any]]] = None,
        backend: Backend = CORE,
        **overrides: Any,
    ) -> None:
        #: The occupancy map it was made from, if any (its point-robot queries use the grid engine).
        self.map = source if hasattr(source, "occupied") and hasattr(source, "grid") else None
        if hasattr(source, "occupied") and hasattr(source, "scenario"):
            x0, y0, x1, y1 = source.bounds
            centre = (0.5 * (x0 + x1), 0.5 * (y0 + y1))  # the ends are given per query
            scenario = source.scenario(centre, centre, robot_radius or 0.0)
        else:
            scenario = check_scenario(source, "source")
            if robot_radius is not None:
                scenario = scenario.replace(robot_radius=robot_radius)
        self.scenario = scenario
        # A map asks for a clearance (its inflation band, or the robot's radius) unless chosen.
        self.config = Config.resolve_for(scenario, config, **overrides)
        self.backend = check_backend(backend)
        #: The prepared environment (of the workspace's own margins).
        self.environment = self.backend.environment(scenario, self.config)
        m = self._grid_map()
        if m is not None and self.config.min_turn_radius == 0:
            # Method ours's seed and repairs (and every roadmap query) from the exact engine.
            x0, y0, _, y1 = m.bounds
            top = None if m.y_down else y1
            self.environment.use_grid(m.grid()._grid, (x0, y0), m.resolution, top)

    def _grid_map(self) -> Any:
        """The map whose exact grid engine answers this workspace's point-robot queries, or None."""
        point = self.scenario.robot_radius == 0 and self.config.safety_margin == 0
        return self.map if point and self.backend is CORE else None

    def prepare_roadmap(self, time_limit_s: Optional[float] = None) -> Optional[int]:
        """Finds every corner's roadmap edges now, on the core's threads (GIL released), so that no
        later query computes any: on a large map the first queries otherwise pay for the edges of
        the corners they settle (``random2000-20-s2``: 0.7-1.2 ms each until the region is
        cached, 0.09-0.13 ms after; this takes 0.06-0.1 s there on 2 threads). Queries give the same
        answers either way. Returns the number of edges (each pair of corners once), or None
        where nothing is cached (the reference backend; more than 20 000 corners). time_limit_s:
        seconds, None for no limit; past it, TimeoutError (the edges that earlier queries found
        stay cached; this call keeps none). Ctrl-C raises KeyboardInterrupt."""
        if time_limit_s is not None and not (
            isinstance(time_limit_s, (int, float))
            and not isinstance(time_limit_s, bool)
            and time_limit_s > 0
        ):
            raise ValueError(
                f"time_limit_s: must be a positive number of seconds, got {time_limit_s!r}"
            )
        directed = self.backend.prepare_roadmap(
            self.environment, None if time_limit_s is None else float(time_limit_s)
        )
        return None if directed is None else directed // 2  # the core counts both ends

    def query(self, start: Sequence[float], goal: Sequence[float]) -> Scenario:
        """The scenario of one query: the workspace's, with these ends, sharing its preparation."""
        return self.scenario.with_ends(tuple(start), tuple(goal))

    def _config(self, config: Any, overrides: Mapping[str, Any]) -> Config:
        base = self.config if config is None else Config.resolve(config)
        return Config.resolve(base, **overrides) if overrides else base

    def roadmap_path(self, start: Sequence[float], goal: Sequence[float]) -> Optional[np.ndarray]:
        """``gapath_rs.roadmap_path`` from start to goal on the prepared workspace. On an occupancy
        map, for a point robot without a safety margin, the exact grid engine answers instead
        (``OccupancyMap.shortest_path``: the GPPC rules, corners exact, starts on double corners
        accepted)."""
        m = self._grid_map()
        if m is not None:
            return m.shortest_path(start, goal, time_limit_s=self.config.time_limit_s)
        return roadmap_path(self.query(start, goal), self.backend, self.config)

    def plan(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        method: str = "proposed",
        seed: int = 0,
        config: Optional[Union[Config, Mapping[str, Any]]] = None,
        timed: Optional[bool] = None,
        **overrides: Any,
    ) -> PlanResult:
        """``gapath_rs.plan`` from start to goal on the prepared workspace (``timed`` as there: in
        time among the moving obstacles by default when the workspace has any). On an occupancy
        map, for a point robot without a safety margin or turning radius, method ours seeds and
        repairs from the exact grid engine (its seed turns exactly at the cells' corners); the
        fitness still judges on the map's rectangles, whose plugs refuse a start or goal on a
        double corner."""
        cfg = self._config(config, overrides)
        return plan(self.query(start, goal), method, seed, cfg, self.backend, timed)

    def plan_many(
        self,
        queries: Sequence[Tuple[Sequence[float], Sequence[float]]],
        method: str = "proposed",
        seeds: Union[int, Sequence[int]] = 0,
        config: Optional[Union[Config, Mapping[str, Any]]] = None,
        timed: Optional[bool] = None,
        **overrides: Any,
    ) -> List[PlanResult]:
        """``gapath_rs.plan_many`` over (start, goal) queries, in parallel on the core's threads
        (``timed`` as for ``plan``)."""
        cfg = self._config(config, overrides)
        scs = [self.query(s, g) for s, g in queries]
        return plan_many(scs, method, seeds, cfg, self.backend, timed=timed)

    def __repr__(self) -> str:
        return (
            f"Workspace({self.scenario.name or 'unnamed'}: {len(self.scenario.obstacles)} obstacles,"
            f" robot radius {self.scenario.robot_radius}, {self.backend.name})"
        )
