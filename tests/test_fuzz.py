"""The fuzz targets of tests/fuzz_targets.py, briefly (bench/fuzz.py runs them for long): hostile
devices, hostile hosts, noisy touch chips and random WebGL call sequences find nothing."""
import pytest

import fuzz_targets


@pytest.mark.parametrize("target", sorted(fuzz_targets.TARGETS))
def test_fuzz_target_finds_nothing(target):
    result = fuzz_targets.TARGETS[target](seed=12, budget_s=2.0)
    assert result["findings"] == []
    assert result["inputs"] >= fuzz_targets.MIN_INPUTS  # it really ran
    if target == "touch":
        assert result["events"] > 0  # the noise did produce touches to check


def test_webgl_target_reports_a_broken_error_model(monkeypatch):
    """The WebGL target can fail: a lineWidth that forgets INVALID_VALUE is found."""
    import tinygl

    ctx_type = type(tinygl.create_context(4, 4))
    monkeypatch.setattr(ctx_type, "lineWidth", lambda self, width: None)
    result = fuzz_targets.webgl(seed=3, budget_s=0.5)
    assert any("op 6" in f for f in result["findings"])
