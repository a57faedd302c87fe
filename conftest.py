"""Test configuration shared by tests/, proofs/ and the doctests of the package.

Hypothesis profiles:

- ``ci`` (default): bounded examples, derandomised, no deadline — what the README's
  test command runs on 2 cores within its time budget;
- ``dev``: more examples, random seeds, for local bug hunting
  (``HYPOTHESIS_PROFILE=dev python -m pytest``).

The engine's compiled tier (numba) is not built by counting applications here
(``GMAPREWRITE_JIT_AFTER=never``): a test's path and cost must not depend on what the
tests before it applied; ``tests/engine/test_jit.py`` asks for it explicitly.
"""

import os

os.environ.setdefault("GMAPREWRITE_JIT_AFTER", "never")

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    max_examples=40,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    print_blob=True,
)
settings.register_profile(
    "dev",
    max_examples=300,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    print_blob=True,
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
