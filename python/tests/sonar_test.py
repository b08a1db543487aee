"""fls3d.SonarModel: sonar.json or keyword fields, projection round trips."""
import json
import os

import numpy as np
import pytest

import fls3d
from conftest import SAMPLE


def test_sonar_json_and_keywords_agree():
    from_file = fls3d.SonarModel(os.path.join(SAMPLE, "sonar.json"))
    fields = json.load(open(os.path.join(SAMPLE, "sonar.json")))
    from_fields = fls3d.SonarModel(**fields)
    assert from_file.shape == from_fields.shape == (fields["num_range_bins"],
                                                    fields["num_beams"])
    assert from_file.geometry == from_fields.geometry
    span = fields["range_max_m"] - fields["range_min_m"]
    assert from_file.range_resolution_m == pytest.approx(
        span / fields["num_range_bins"])
    assert from_file.max_elevation_rad == pytest.approx(
        np.radians(fields["elevation_aperture_deg"] / 2))


def test_pixel_centres_round_trip_through_eq_3():
    sonar = fls3d.SonarModel(range_min_m=1.0, range_max_m=5.0,
                             num_range_bins=40, num_beams=16,
                             azimuth_fov_deg=30.0, elevation_aperture_deg=14.0)
    ranges, azimuths = sonar.pixel_centres()
    assert ranges.shape == (40,) and azimuths.shape == (16,)
    assert ranges[0] == pytest.approx(1.0 + 0.5 * 0.1)
    rows, cols = np.meshgrid(np.arange(40.0), np.arange(16.0), indexing="ij")
    pixels = np.stack([rows.ravel(), cols.ravel()], axis=1)
    phi = np.linspace(-0.12, 0.12, len(pixels))
    points = sonar.unproject(pixels, phi)
    # Eq. 3 by hand at the pixel centres.
    r = ranges[rows.ravel().astype(int)]
    theta = azimuths[cols.ravel().astype(int)]
    expected = np.stack([r * np.cos(phi) * np.cos(theta),
                         r * np.cos(phi) * np.sin(theta), r * np.sin(phi)], 1)
    np.testing.assert_allclose(points, expected, atol=1e-12)
    back, visible = sonar.project(points)
    np.testing.assert_allclose(back, pixels, atol=1e-9)
    assert visible.all()
    outside, visible = sonar.project(np.array([[3.0, 0.0, 1.0],
                                               [30.0, 0.0, 0.0]]))
    assert not visible.any()


def test_bad_fields_raise_naming_the_field():
    fields = json.load(open(os.path.join(SAMPLE, "sonar.json")))
    with pytest.raises(ValueError, match="num_beams"):
        fls3d.SonarModel(**{**fields, "num_beams": 1})
    with pytest.raises(ValueError, match="range_max_m"):
        fls3d.SonarModel(**{k: v for k, v in fields.items()
                            if k != "range_max_m"})
    with pytest.raises(ValueError, match="no_such.json"):
        fls3d.SonarModel("no_such.json")
