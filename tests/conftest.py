"""Hypothesis profiles.

'quick' (default, what CI runs): deterministic. ``derandomize=True`` seeds every test
from a hash of the test itself and ``database=None`` keeps earlier failures from being
replayed, so a run tests the same examples every time: a mutant that the suite kills is
killed on every run, not by luck (tools/mutate.py relies on this). 120 examples per
property keeps the whole suite within a few minutes on 2 cores.

'thorough' (local use: ``HYPOTHESIS_PROFILE=thorough pytest``): random, 2000 examples,
with the example database, for long hunts.
"""
import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "quick", max_examples=120, deadline=None, derandomize=True, database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "quick"))
