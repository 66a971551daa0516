"""The sample scenarios and maps shipped with the package (the ``examples/`` of a checkout).

``path(name)`` is the installed file's path, e.g. ``gapath_rs.examples.path("paper_n5.json")``:
- ``paper_n5.json``, ``cluttered_n10.json``: two shared scenarios, with their exact shortest lengths;
- ``crossing.json``, ``door.json``: dynamic scenarios (a moving square; a door that closes);
- ``carts.json``: carts on piecewise-linear trajectories;
- ``bay.json``, ``kerb.json``: reversing scenes (a dead end to back into, facing out: goal heading
  -pi/2; a gap between two parked cars along a kerb: start and goal heading 0);
- ``arena.map`` + ``arena.map.scen``: a MovingAI grid map (49 x 49 cells) and its 160 queries;
- ``depot.yaml`` + ``depot.pgm``: a ROS map_server map (604 x 307 pixels of 0.05 m).
"""

from __future__ import annotations

import os
from typing import List

_HERE = os.path.dirname(os.path.abspath(__file__))


def names() -> List[str]:
    """The sample files' names."""
    return sorted(f for f in os.listdir(_HERE) if not f.startswith(("_", ".")))


def path(name: str) -> str:
    """The path of the sample file ``name`` (one of ``names()``); ValueError for another name."""
    if name not in names():
        raise ValueError(f"no sample file {name!r}; the samples are {', '.join(names())}")
    return os.path.join(_HERE, name)
