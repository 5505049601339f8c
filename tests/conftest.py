"""Hypothesis profiles: 'quick' (default, keeps the suite well under 10 minutes on 2 cores)
and 'thorough' (local use: HYPOTHESIS_PROFILE=thorough pytest)."""
import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "quick", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile(
    "thorough", max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "quick"))
