"""fls3d.solve and fls3d.diagnose against the fls3d command."""
import json
import re
import shutil
import threading
import time

import numpy as np
import pytest

import fls3d
from conftest import SAMPLE, cli_error, run_cli


def solve(t, sonar, **options):
    return fls3d.solve(t["target"], t["sources"], t["source_from_target"],
                       sonar, mask=t["mask"], **options)


def test_solve_equals_the_command(sample, triplet, cli_solution):
    cli_elevation, out = cli_solution
    elevation, report = solve(triplet, sample.sonar, threads=2)
    assert elevation.dtype == np.float32
    assert elevation.shape == sample.sonar.shape
    np.testing.assert_array_equal(np.isnan(elevation), np.isnan(cli_elevation))
    solved = ~np.isnan(elevation)
    assert solved.sum() > 0.9 * triplet["mask"].sum()
    assert np.max(np.abs(elevation[solved] - cli_elevation[solved])) <= 1e-6
    cli_report = json.loads(
        (out / f"{triplet['target_name']}.report.json").read_text())
    for key in ("usable", "iterations", "num_parameters", "pixels",
                "options"):
        assert report[key] == cli_report[key], key
    # The command compares with the sequence's truth; the call with a truth
    # given does the same, and without one has no comparison.
    assert "ground_truth" not in report
    _, with_truth = solve(triplet, sample.sonar, threads=2,
                          truth=triplet["truth_elevation_rad"])
    assert set(with_truth) | {"frame"} == set(cli_report)
    assert with_truth["ground_truth"]["mae_rad"] == pytest.approx(
        cli_report["ground_truth"]["mae_rad"], abs=1e-6)
    with pytest.raises(ValueError, match=r"truth: shape \(4, 4\)"):
        solve(triplet, sample.sonar, truth=np.zeros((4, 4), np.float32))
    assert report["final_cost"] == pytest.approx(cli_report["final_cost"],
                                                 rel=1e-9)


def test_solve_beats_a_constant_guess(sample, triplet):
    elevation, _ = solve(triplet, sample.sonar)
    truth = triplet["truth_elevation_rad"]
    both = ~np.isnan(elevation) & ~np.isnan(truth)
    mae = np.mean(np.abs(elevation[both] - truth[both]))
    constant = np.mean(np.abs(truth[both] - np.mean(truth[both])))
    assert mae < 0.5 * constant, (mae, constant)


def test_bad_option_raises_the_commands_message(sample, triplet, tmp_path):
    for flag, value in (("beta", 2.0), ("pyramid_levels", 0),
                        ("linear_solver", "dense_qr"), ("sweep_hypotheses", 1),
                        ("sweep_cost", "census"),
                        ("threads", -1)):
        cli = run_cli("solve", "--dataset", SAMPLE, "--output", tmp_path,
                      f"--{flag}={value}", check=False)
        with pytest.raises(ValueError) as raised:
            solve(triplet, sample.sonar, **{flag: value})
        assert str(raised.value) == cli_error(cli), flag


def test_bad_input_raises(sample, triplet):
    sonar = sample.sonar
    with pytest.raises(ValueError, match="illegal value 'True' specified for "
                       "double flag 'beta'"):
        solve(triplet, sonar, beta=True)
    with pytest.raises(ValueError, match="int32 flag 'max_iterations'"):
        solve(triplet, sonar, max_iterations=2.5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'gamma'"):
        solve(triplet, sonar, gamma=1.0)
    with pytest.raises(ValueError, match=r"target: shape \(4, 4\)"):
        fls3d.solve(np.zeros((4, 4), np.float32), triplet["sources"],
                    triplet["source_from_target"], sonar)
    with pytest.raises(ValueError, match="same length"):
        fls3d.solve(triplet["target"], triplet["sources"][:1],
                    triplet["source_from_target"], sonar)
    bad_motion = [m.copy() for m in triplet["source_from_target"]]
    bad_motion[1][0, 0] = 3.0
    with pytest.raises(ValueError, match=r"source_from_target\[1\]"):
        fls3d.solve(triplet["target"], triplet["sources"], bad_motion, sonar)
    nan_target = triplet["target"].copy()
    nan_target[0, 0] = np.nan
    with pytest.raises(ValueError, match="target"):
        fls3d.solve(nan_target, triplet["sources"],
                    triplet["source_from_target"], sonar)


def test_every_flag_of_the_commands_is_an_option():
    # The flags a command takes, as its --help lists them (apps/commands.cc).
    def flags(command):
        text = run_cli(command, "--help").stdout
        return set(re.findall(r"^  --(\w+) \(", text, re.M))

    folders = {"dataset", "frame", "output"}  # not options: the CLI's files
    solve_options = set(fls3d.solve_options())
    assert "refine_motion" in flags("solve")  # the motion flags are listed
    assert flags("solve") - folders <= solve_options
    assert "threads" in solve_options
    # diagnose's own flags; --solution is a folder of `fls3d solve`:
    # diagnose(elevation=...).
    assert "posterior" in flags("diagnose")
    assert (flags("diagnose") - flags("solve") - {"solution"}
            <= set(fls3d.diagnose_options()))
    assert fls3d.solve_options()["beta"] == 0.3
    assert fls3d.solve_options()["motion_prior_rot_deg"] == pytest.approx(0.3)


def test_solve_releases_the_gil(sample, triplet):
    done = threading.Event()

    def work():
        solve(triplet, sample.sonar, threads=1, max_iterations=20)
        done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    seconds = time.perf_counter() - start
    # With the GIL held by the solve this loop would not run until it ends.
    assert ticks >= min(20, 0.2 * seconds / 0.001), (ticks, seconds)


def test_diagnose_equals_the_command(sample, triplet, cli_solution, tmp_path):
    cli_elevation, solution = cli_solution
    run_cli("diagnose", "--dataset", SAMPLE, "--frame",
            triplet["target_name"], "--solution", solution, "--output",
            tmp_path, "--threads", 2)
    name = triplet["target_name"]
    cli = json.loads((tmp_path / f"{name}.diagnosis.json").read_text())
    result = fls3d.diagnose(triplet["target"], triplet["sources"],
                            triplet["source_from_target"], sample.sonar,
                            mask=triplet["mask"], elevation=cli_elevation,
                            threads=2)
    assert result["verdict"] == cli["verdict"]
    assert result["observable_fraction"] == pytest.approx(
        cli["observable_fraction"], rel=1e-9)
    for key in ("sigma", "sigma_data"):
        expected = np.load(tmp_path / f"{name}.{key}.npy")
        got = result[key + "_rad"]
        # Where the data say (almost) nothing, sigma_data = sqrt(s^2 / H_pp)
        # with H_pp near 0 is round-off (1e13 rad, or inf on one side: one
        # pixel of the speckle-smoothed solution had inf against 4e15), so
        # "no information" is anything beyond 1e6 rad; compare the sigmas
        # that mean something, below the aperture.
        def informed(sigma):
            return np.isfinite(sigma) & (sigma < 1e6)
        np.testing.assert_array_equal(informed(got), informed(expected))
        meaningful = np.isfinite(expected) & (expected < 0.25)
        assert meaningful.sum() > 0.5 * np.isfinite(expected).sum(), key
        np.testing.assert_allclose(got[meaningful], expected[meaningful],
                                   rtol=1e-6)
    with pytest.raises(ValueError) as raised:
        fls3d.diagnose(triplet["target"], triplet["sources"],
                       triplet["source_from_target"], sample.sonar,
                       effective_from=2.0)
    bad = run_cli("diagnose", "--dataset", SAMPLE, "--output", tmp_path,
                  "--effective_from=2", check=False)
    assert str(raised.value) == cli_error(bad)


def test_diagnose_refine_motion_equals_the_command(sample, triplet, tmp_path):
    # Issue 16: with refine_motion the diagnosis holds the refined motions
    # fixed and reports them, as `fls3d diagnose --refine_motion` does.
    name = triplet["target_name"]
    run_cli("diagnose", "--dataset", SAMPLE, "--frame", name,
            "--refine_motion", "--output", tmp_path, "--threads", 2)
    cli = json.loads((tmp_path / f"{name}.diagnosis.json").read_text())
    result = fls3d.diagnose(triplet["target"], triplet["sources"],
                            triplet["source_from_target"], sample.sonar,
                            mask=triplet["mask"], refine_motion=True,
                            threads=2)
    assert result["observable_fraction"] == pytest.approx(
        cli["observable_fraction"], rel=1e-6)
    assert len(result["refined_motions"]) == 2
    assert result["elevation_error_from_motion"]["expected_mae_rad"] == \
        pytest.approx(cli["elevation_error_from_motion"]["expected_mae_rad"],
                      rel=5e-5)  # round-off: 1.4e-6, 1.05e-5 since the
    # sample's finest level is speckle-smoothed (each front end gives the
    # same figure with 1 and 2 threads; where they part is not traced)
    with pytest.raises(ValueError, match="cannot take elevation"):
        fls3d.diagnose(triplet["target"], triplet["sources"],
                       triplet["source_from_target"], sample.sonar,
                       elevation=result["elevation_rad"], refine_motion=True)


def test_refine_motion_takes_the_frames_navigation_sigma(tmp_path):
    # frames.csv's per-frame navigation sigma sets refine_motion's prior in
    # the CLI (io/triplet_problem.h: per source sqrt(s_source^2 +
    # s_target^2)); the triplet's arrays carry it, so that solve and
    # diagnose of seq.triplet(i) equal the commands on such a sequence.
    # Before, they solved with the options' 0.3 deg / 5 mm: here expected
    # MAE from the motions 0.0204 rad against the CLI's 0.0549.
    shutil.copytree(SAMPLE, tmp_path / "seq")
    frames = tmp_path / "seq" / "frames.csv"
    lines = frames.read_text().splitlines()
    frames.write_text("\n".join([lines[0] + ",rot_sigma_deg,trans_sigma_m"] +
                                [line + ",0.6,0.01" for line in lines[1:]]) +
                      "\n")
    seq = fls3d.read_sequence(tmp_path / "seq")
    t = seq.triplet(0)
    name = t["target_name"]
    expected = [np.hypot(0.6, 0.6) * np.pi / 180.0] * 3 + \
        [np.hypot(0.01, 0.01)] * 3
    for sigma in t["motion_prior_sigma"]:
        np.testing.assert_allclose(sigma, expected, rtol=1e-12)
    run_cli("diagnose", "--dataset", tmp_path / "seq", "--frame", name,
            "--refine_motion", "--output", tmp_path / "d", "--threads", 2)
    cli = json.loads((tmp_path / "d" / f"{name}.diagnosis.json").read_text())
    result = fls3d.diagnose(t["target"], t["sources"],
                            t["source_from_target"], seq.sonar,
                            mask=t["mask"],
                            motion_prior_sigma=t["motion_prior_sigma"],
                            refine_motion=True, threads=2)
    # The tolerances: the motions' 4 x 4 round trip moves the speckle-
    # smoothed refine_motion solve more than the raw one (expected MAE
    # 1.8e-4 relative apart, 3.5e-6 with speckle_smoothing_px 0; the map
    # by a median 2.1e-5 rad, max 1.5e-4, against 3.1e-6 and 5.4e-5):
    # still far below the 6.5e-3 rad that the options' sigma made. The
    # observable fraction counts pixels across a threshold: 0.09961 against
    # 0.09931 (3e-3).
    assert result["elevation_error_from_motion"]["expected_mae_rad"] == \
        pytest.approx(cli["elevation_error_from_motion"]["expected_mae_rad"],
                      rel=5e-4)
    assert result["observable_fraction"] == pytest.approx(
        cli["observable_fraction"], rel=1e-2)
    run_cli("solve", "--dataset", tmp_path / "seq", "--frame", name,
            "--refine_motion", "--output", tmp_path / "s", "--threads", 2)
    elevation, report = fls3d.solve(
        t["target"], t["sources"], t["source_from_target"], seq.sonar,
        mask=t["mask"], motion_prior_sigma=t["motion_prior_sigma"],
        refine_motion=True, threads=2)
    cli_elevation = np.load(tmp_path / "s" / f"{name}.elevation.npy")
    cli_report = json.loads((tmp_path / "s" / f"{name}.report.json")
                            .read_text())
    solved = ~np.isnan(elevation)
    error = np.abs(elevation[solved] - cli_elevation[solved])
    # The motions' 4 x 4 round trip moves a refine_motion solve by up to
    # 7e-5 rad without any sigma; the options' sigma moved it by 6.5e-3.
    assert np.median(error) <= 5e-5 and np.max(error) <= 5e-4
    assert report["elevation_error_from_motion"]["expected_mae_rad"] == \
        pytest.approx(
            cli_report["elevation_error_from_motion"]["expected_mae_rad"],
            rel=5e-4)
    # A sigma that is neither all zero nor all positive is refused.
    with pytest.raises(ValueError, match="motion_prior_sigma"):
        fls3d.solve(t["target"], t["sources"], t["source_from_target"],
                    seq.sonar, motion_prior_sigma=[[0.01] * 5 + [0.0]] * 2)
