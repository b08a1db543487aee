"""fls3d.motion_verdict against `fls3d motion-field --verdict`."""
import json
import math

import pytest

import fls3d
from conftest import run_cli


@pytest.mark.parametrize("flag,value,verdict", [("wx", 10.0, "effective"),
                                                ("tx", 0.1, "degenerate")])
def test_verdict_equals_the_command(tmp_path, flag, value, verdict):
    run_cli("motion-field", "--verdict", f"--{flag}={value}", "--output",
            tmp_path)
    cli = json.loads((tmp_path / "verdict.json").read_text())
    result = fls3d.motion_verdict(**{flag: value})
    assert result["verdict"] == cli["verdict"] == verdict
    assert result == cli


def test_bad_motion_raises():
    with pytest.raises(ValueError):
        fls3d.motion_verdict(wx=math.nan)
    with pytest.raises(TypeError):
        fls3d.motion_verdict(vx=1.0)
