"""fls3d.motion_verdict against `fls3d motion-field --verdict`."""
import json
import math

import numpy as np
import pytest

import fls3d
from conftest import cli_error, run_cli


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


def test_motion_field_equals_the_command_and_the_paper(tmp_path):
    run_cli("motion-field", "--range_m=3.5", "--elevation_deg=3.5", "--wx=10",
            "--output", tmp_path)
    csv = np.loadtxt(tmp_path / "motion_field.csv", delimiter=",",
                     comments="#", skiprows=3)
    field = fls3d.motion_field(range_m=3.5, elevation_deg=3.5, wx=10.0)
    columns = ["theta_deg", "dx_exact_m", "dy_exact_m", "dx_approx_m",
               "dy_approx_m"]
    assert len(field["theta_deg"]) == csv.shape[0] == 61
    for c, name in enumerate(columns):
        np.testing.assert_allclose(field[name], csv[:, c], rtol=1e-7,
                                   atol=1e-12)
    # Fig. 4(a): dy = -r wx tan(phi) cos^2(theta) at theta = 0.
    centre = int(np.argmin(np.abs(field["theta_deg"])))
    expected = -3.5 * math.radians(10.0) * math.tan(math.radians(3.5))
    assert field["dy_exact_m"][centre] == pytest.approx(expected, rel=1e-3)


@pytest.mark.parametrize("flags,keywords", [
    (["--range_m=-1"], {"range_m": -1.0}),
    (["--wx=1e308"], {"wx": 1e308}),
    (["--azimuth_step_deg=0"], {"azimuth_step_deg": 0.0}),
])
def test_motion_field_bad_value_has_the_command_message(tmp_path, flags,
                                                        keywords):
    message = cli_error(run_cli("motion-field", *flags, check=False))
    with pytest.raises(ValueError) as raised:
        fls3d.motion_field(**keywords)
    assert str(raised.value) == message
