"""fls3d.read_sequence on the shipped sample sequence (FORMAT.md)."""
import numpy as np
import pytest

import fls3d
from conftest import SAMPLE


def test_reads_the_sample(sample):
    assert sample.frames and sample.triplets
    assert len(sample.images) == len(sample.frames)
    target, prev, nxt = sample.triplets[0]
    image = sample.images[target]
    assert image.dtype == np.float32 and image.shape == sample.sonar.shape
    assert 0.0 <= image.min() and image.max() <= 1.0
    mask = sample.masks[target]
    assert mask.shape == image.shape and set(np.unique(mask)) <= {0, 1}
    truth = sample.elevation(target)
    assert truth.shape == image.shape
    for name in (target, prev, nxt):
        pose = sample.poses[name]
        assert pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3),
                                   atol=1e-9)


def test_triplet_arrays_follow_format_md(sample):
    t = sample.triplet(0)
    target, prev, nxt = sample.triplets[0]
    assert t["target_name"] == target and t["source_names"] == (prev, nxt)
    np.testing.assert_array_equal(t["target"], sample.image(target))
    np.testing.assert_array_equal(t["sources"][1], sample.image(nxt))
    # source_from_target = inverse(world_from_sonar[s]) world_from_sonar[t]
    expected = np.linalg.inv(sample.poses[prev]) @ sample.poses[target]
    np.testing.assert_allclose(t["source_from_target"][0], expected,
                               atol=1e-9)
    assert sample.triplet(target)["target_name"] == target


def test_missing_or_bad_input_raises(tmp_path, sample):
    with pytest.raises(ValueError, match="sonar.json"):
        fls3d.read_sequence(tmp_path)
    with pytest.raises(KeyError):
        sample.images["no_such_frame"]
    with pytest.raises(IndexError):
        sample.triplet(len(sample.triplets))
