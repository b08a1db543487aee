"""fls3d.LabelDataset over a `fls3d label` run of the sample."""
import csv

import numpy as np
import pytest

import fls3d
from conftest import SAMPLE, run_cli


@pytest.fixture(scope="module")
def label_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("label")
    run_cli("label", "--dataset", SAMPLE, "--output", out, "--threads", 2)
    return out


def test_dataset_round_trips_the_label_files(label_run, sample):
    with open(label_run / "manifest.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    ok = [r for r in rows if r["status"] == "ok"]
    assert ok, rows
    dataset = fls3d.LabelDataset(label_run / "manifest.csv")
    assert len(dataset) == len(ok)
    everything = fls3d.LabelDataset(
        label_run / "manifest.csv",
        statuses=("ok", "degenerate", "not_converged", "failed"))
    assert len(everything) == len(rows)
    for i, row in enumerate(ok):
        item = dataset[i]
        assert item["frame"] == row["frame"]
        np.testing.assert_array_equal(item["image"], sample.image(row["frame"]))
        np.testing.assert_array_equal(
            item["elevation"], np.load(label_run / row["elevation"]))
        np.testing.assert_array_equal(item["sigma"],
                                      np.load(label_run / row["sigma"]))
        assert item["mask"].dtype == bool
        assert item["mask"].sum() == int(row["num_training_pixels"])
        assert item["elevation"].shape == sample.sonar.shape
    with pytest.raises(IndexError):
        dataset[len(dataset)]


def test_bad_manifest_raises_naming_the_file(tmp_path):
    bad = tmp_path / "manifest.csv"
    bad.write_text("index,frame\n0\n")
    with pytest.raises(ValueError, match="manifest.csv"):
        fls3d.LabelDataset(bad)
