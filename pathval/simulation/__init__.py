"""Monte-Carlo rollouts of the damping controller in a physics engine (``pathval simulate``).

Holds the sampling of realizations (``realization``), one rollout in pymunk (``engine``),
the Monte-Carlo run set beside the certified verdict (``montecarlo``), each rollout held
against the reachable tube (``tube_check``) and the figure (``plot``); the command
``pathval simulate`` is :mod:`pathval.interface.cmd_simulate`. An interface-level package:
it may use every stage of the pipeline and :mod:`pathval.interface`'s helpers (never
:mod:`pathval.cli`); pymunk is an optional dependency (``pathval[sim]``), imported when a
rollout runs.
"""

from .realization import Realization, sample_realization, realization_rng
from .engine import Rollout, Event, Tolerances, default_tolerances, rollout
from .montecarlo import SimulationReport, simulate, is_defect
from .tube_check import TubeCheck, check_rollout

__all__ = ["Realization", "sample_realization", "realization_rng", "Rollout", "Event",
           "Tolerances", "default_tolerances", "rollout", "SimulationReport", "simulate",
           "is_defect", "TubeCheck", "check_rollout"]
