"""Planning nominal paths with OMPL, every motion certified by pathval (``pathval plan``).

Holds the planner (``planner``: the OMPL problem, the certified state and motion
validity, simplification, verification), writing the planned task (``output``), the
figure of the planner's tree (``plot``); the command ``pathval plan`` is
:mod:`pathval.interface.cmd_plan`. An interface-level package: it may use every stage of the
pipeline and :mod:`pathval.interface`'s helpers (never :mod:`pathval.cli`); OMPL is an
optional dependency (``pathval[plan]``), imported when a plan is made.
"""

from .planner import PlanResult, plan, PLANNERS, DEFAULT_PLANNER, canonical

__all__ = ["PlanResult", "plan", "PLANNERS", "DEFAULT_PLANNER", "canonical"]
