"""fls3d: per-pixel elevation of 2D forward-looking sonar images.

The C++ library (Ceres) behind the `fls3d` command, with numpy arrays in and
out (float32 H x W images, 4 x 4 transforms). See docs/python.md.

    import fls3d
    seq = fls3d.read_sequence("datasets/sample")
    t = seq.triplet(0)
    elevation, report = fls3d.solve(t["target"], t["sources"],
                                    t["source_from_target"], seq.sonar,
                                    mask=t["mask"], threads=2)
"""
from collections.abc import Mapping

from . import _fls3d
from ._fls3d import (Sequence, SonarModel, diagnose, diagnose_options,
                     motion_field, motion_verdict, read_image, solve,
                     solve_options)
from .label_dataset import LabelDataset

__all__ = [
    "LabelDataset", "Sequence", "SonarModel", "diagnose", "diagnose_options",
    "motion_field", "motion_verdict", "read_image", "read_sequence", "solve",
    "solve_options"
]


class _Frames(Mapping):
    """Frame name -> array, read from the folder when looked up."""

    def __init__(self, names, read):
        self._names = list(names)
        self._read = read

    def __getitem__(self, name):
        if name not in self._names:
            raise KeyError(name)
        return self._read(name)

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)


def read_sequence(path):
    """A sequence folder (FORMAT.md): .sonar (SonarModel), .frames (names in
    time order), .poses (name -> world_from_sonar 4 x 4), .triplets
    ((target, prev, next) names), .images and .masks (name -> float32 /
    uint8 H x W, read on access), .triplet(i) (the arrays solve() takes).
    Errors (missing or malformed files) raise ValueError naming the file."""
    sequence = _fls3d._read_sequence(str(path))
    sequence.images = _Frames(sequence.frames, sequence.image)
    sequence.masks = _Frames(sequence.frames, sequence.mask)
    return sequence

