"""The global roadmap of method ours (not the paper's): the reduced visibility graph of a, b and
every obstacle's free expanded corner, which holds the Euclidean shortest path around polygons;
the A*-guided Dijkstra that searches it (and the paper's blob graph, ``visibility``); the
shortest-path trees grown past a query's goal. The plain search: every edge tested as it is met.

Twin: ``rust/src/roadmap.rs`` with ``corner_edges.rs`` and ``taut.rs`` (which add cached
edges, shadows, rings of cells and, toward a query's goal, the taut-path pruning, each proved
there to give what this plain search gives; a grown tree is this plain search's).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple

from .environment import Environment
from .geometry import Corner, Point, dist


def shortest_path(
    a: Point,
    b: Point,
    corners: Sequence[Corner],
    tangent_slack: Optional[float],
    free: Callable[[Point, Point], bool],
    lazy_ends: bool = False,
    grow: Optional["Grow"] = None,
) -> Optional[List[Point]]:
    """Dijkstra on the visibility graph of a, b and ``corners`` (nodes 0, 1, 2...), guided by the
    straight-line distance to b (A*). Nodes are joined where ``free`` says the segment is; with
    ``tangent_slack`` (see ``Corner.tangent``) only where it is also tangent to the obstacle at each
    corner end (the reduced visibility graph). Edges are tested lazily, only when they would shorten
    the known distance to their end; ties go to the lowest node. With ``lazy_ends`` (the global
    roadmap), the edges from a and those to b are tested only when their entry is popped (lazy A*:
    still a shortest path; a's edges to every corner would otherwise each cost a test). An entry is
    (estimate, node, pending, parent), popped smallest first. Returns the corners between a and b, or
    None when b cannot be reached.
    With ``grow``, the search goes on past b (see ``roadmap_tree``)."""
    n = len(corners) + 2
    grow = grow or Grow(math.inf, 0)  # not grown: the search stops at b

    def point(i: int) -> Point:
        """Node i of the graph: a, b, then the corners."""
        return a if i == 0 else b if i == 1 else corners[i - 2].p

    d = [math.inf] * n
    prev = [-1] * n
    done = [False] * n
    d[0] = 0.0
    open_ = [(dist(a, b), 0, 0, 0)]
    relax = Relax(corners, tangent_slack, free, lazy_ends, b, d, prev, done, open_)
    while open_:
        estimate, u, pending, parent = heapq.heappop(open_)
        if estimate > grow.bound:
            break  # every node left is farther than the tree's bound
        if done[u]:
            continue
        if pending:
            pp, pu = point(parent), point(u)
            if not free(pp, pu):
                continue
            g = d[parent] + dist(pp, pu)
            if g < d[u]:
                d[u] = g
                prev[u] = parent
        if u == 1:
            if grow.reach_goal():
                break
            done[1] = True  # grown past b: b is a leaf (not a corner), the search goes on
            continue
        done[u] = True
        if u >= 2 and grow.settle(u - 2, d[u], prev[u]):
            break
        relax.edges_from(u, point)
    return None if d[1] == math.inf else _corners_to(1, prev, point)


@dataclass
class Relax:
    """A search's state (``shortest_path``), to relax a settled node's edges."""

    corners: Sequence[Corner]
    tangent_slack: Optional[float]
    free: Callable[[Point, Point], bool]
    lazy_ends: bool
    b: Point
    d: List[float]
    prev: List[int]
    done: List[bool]
    open_: list

    def edges_from(self, u: int, point: Callable[[int], Point]) -> None:
        """Relaxes every edge u->v to an unsettled node v that would shorten v's distance, is
        tangent at its corner ends and free (lazy ends: entered untested)."""
        d, prev, open_, corners = self.d, self.prev, self.open_, self.corners
        pu = point(u)
        for v in range(1, len(d)):
            if self.done[v]:
                continue
            pv = point(v)
            length = dist(pu, pv)
            nd = d[u] + length
            if nd >= d[v] or not _tangent_ends(corners, u, v, pu, pv, length, self.tangent_slack):
                continue
            if self.lazy_ends and (u == 0 or v == 1):
                heapq.heappush(open_, (nd + dist(pv, self.b), v, 1, u))
                continue
            if not self.free(pu, pv):
                continue
            d[v] = nd
            prev[v] = u
            heapq.heappush(open_, (nd + dist(pv, self.b), v, 0, 0))


def _corners_to(v: int, prev: Sequence[int], point: Callable[[int], Point]) -> List[Point]:
    """The points of the nodes between node 0 and node v, following ``prev`` back from v."""
    seq = []
    i = prev[v]
    while i != 0:
        seq.append(point(i))
        i = prev[i]
    seq.reverse()
    return seq


def _tangent_ends(
    corners: Sequence[Corner],
    u: int,
    v: int,
    pu: Point,
    pv: Point,
    length: float,
    slack: Optional[float],
) -> bool:
    """The reduced graph's rule for edge u->v: tangent to the obstacle at each corner end (always
    true without ``slack``)."""
    if slack is None:
        return True
    w = (pv[0] - pu[0], pv[1] - pu[1])
    return not (
        (u >= 2 and not corners[u - 2].tangent(w, length, slack))
        or (v >= 2 and not corners[v - 2].tangent(w, length, slack))
    )


def roadmap_path(env: Environment, a: Point, b: Point) -> Optional[List[Point]]:
    """Ours, not the paper's: the shortest path from a to b on the global roadmap, the reduced
    visibility graph of a, b and every obstacle's free expanded corner (see ``shortest_path``).
    Returns the corners between a and b, or None when b cannot be reached."""
    return shortest_path(a, b, env.corners, env.corner_slack, env.segment_free, lazy_ends=True)


@dataclass
class Grow:
    """A roadmap search grown past its goal into a shortest-path tree (see ``roadmap_tree``)."""

    bound: float  # the largest estimate (distance from a + straight distance to b) settled
    extra: int  # how many corners may settle once b has
    reached: bool = False
    after: int = 0
    # (corner, distance from a, node it came from: 0 is a, then corners + 2), in settling order
    settled: List[Tuple[int, float, int]] = field(default_factory=list)

    def reach_goal(self) -> bool:
        """b has settled; True when the search stops there (no corner may settle after it)."""
        self.reached = True
        return self.extra == 0

    def settle(self, j: int, d: float, prev: int) -> bool:
        """Corner j has settled at distance d from node prev; True when the search stops."""
        self.settled.append((j, d, prev))
        if self.reached:
            self.after += 1
        return self.reached and self.after >= self.extra


class Tree:
    """The corners a ``roadmap_tree`` settled, with their shortest distances from its root."""

    def __init__(self, env: Environment, settled: List[Tuple[int, float, int]]):
        self.env = env
        self.settled = settled
        self.at: Dict[int, int] = {j: k for k, (j, _, _) in enumerate(settled)}

    def distance(self, j: int) -> Optional[float]:
        """Corner j's distance from the root, if it settled."""
        k = self.at.get(j)
        return None if k is None else self.settled[k][1]

    def path_to(self, j: int) -> List[Point]:
        """The points of the tree's path from the root to corner j (settled), root excluded, j
        included."""
        seq = []
        k = self.at[j]
        while True:
            c, _, prev = self.settled[k]
            seq.append(self.env.corners[c].p)
            if prev == 0:
                break
            k = self.at[prev - 2]
        seq.reverse()
        return seq


def roadmap_tree(env: Environment, a: Point, b: Point, bound: float, extra: int) -> Optional[Tree]:
    """The shortest-path tree from a on the global roadmap, as far as a search toward b settles it:
    the search of ``roadmap_path`` goes on past b, settling every corner v with d(a, v) + |vb| <=
    ``bound`` (length units), in the same order, until ``extra`` corners have settled after b. None
    when b cannot be reached."""
    grow = Grow(bound, extra)
    found = shortest_path(
        a,
        b,
        env.corners,
        env.corner_slack,
        env.segment_free,
        lazy_ends=True,
        grow=grow,
    )
    return None if found is None else Tree(env, grow.settled)
