"""Shared test configuration: make tests/ importable (golden.py, reference/) and keep hypothesis quick."""
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile("tinygl", max_examples=50, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("tinygl")


def pytest_report_header(config) -> str:
    """Name the Mesa llvmpipe the conformance tests compare against (or why there is none)."""
    from reference import llvmpipe

    return f"reference: {llvmpipe.version()} (TINYGL_REQUIRE_REFERENCE={llvmpipe.os.environ.get(llvmpipe.REQUIRE_ENV, '0')})"
