"""The suite's float-comparison rule (docs/testing.md): no absolute floor unless one is given."""

import re
from pathlib import Path

import numpy as np
from helpers import approx

TESTS = Path(__file__).parent


def test_approx_rejects_zero_for_a_small_quantity():
    """S_h ~ 3.9e-16 s^2/Hz: 0 must not pass, nor a value off by a factor 2."""
    assert approx(0) != 3.9e-16
    assert approx(3.9e-16, rel=1e-3) != 0.0
    assert approx(3.9e-16, rel=1e-3) != 7.8e-16
    assert approx(3.9e-16, rel=1e-3) == 3.9e-16 * (1 + 1e-4)
    assert approx(np.array([3.9e-16, 1e-29])) != np.zeros(2)


def test_no_test_uses_a_default_absolute_floor():
    """pytest.approx, np.isclose and np.allclose are used only with an explicit absolute tolerance."""
    offenders = []
    for path in sorted(TESTS.glob("*.py")):
        text = path.read_text()
        offenders += [
            f"{path.name}: pytest.approx" for _ in re.finditer(r"pytest\.approx\(", text) if path.name != "helpers.py"
        ]
        for call in re.finditer(r"np\.(?:isclose|allclose)\(", text):
            args = text[call.end() : text.find("\n", call.end())]
            if "atol=" not in args:
                offenders.append(f"{path.name}: {call.group(0)}{args[:40]}")
    assert offenders == []
