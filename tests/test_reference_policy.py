"""A missing Mesa llvmpipe reference is a skip locally and a failure when TINYGL_REQUIRE_REFERENCE=1 (CI)."""
from __future__ import annotations

import pytest
from reference import llvmpipe


def test_missing_reference_skips_without_the_switch(monkeypatch):
    monkeypatch.delenv(llvmpipe.REQUIRE_ENV, raising=False)
    with pytest.raises(pytest.skip.Exception):
        llvmpipe.require_or_skip("no EGL")


def test_missing_reference_fails_with_the_switch(monkeypatch):
    monkeypatch.setenv(llvmpipe.REQUIRE_ENV, "1")
    with pytest.raises(pytest.fail.Exception, match="TINYGL_REQUIRE_REFERENCE=1 requires it"):
        llvmpipe.require_or_skip("no EGL")
