"""A map-style dataset over the output of `fls3d label` (plain numpy)."""
import numpy as np

from . import _fls3d


class LabelDataset:
    """The labelled frames of a `fls3d label` output folder.

    LabelDataset("OUT/manifest.csv") reads the manifest with the library's
    reader (its checks and messages: ValueError naming the file, line and
    column). Item i is a dict of numpy arrays: image (float32 H x W in
    [0, 1]), elevation (float32 rad, NaN where unsolved), sigma (float32
    posterior sigma, rad), mask (bool: the pixels to train on), and frame,
    status. It is a map-style dataset as torch.utils.data expects (__len__,
    __getitem__); torch is not imported here: wrap the arrays with
    torch.from_numpy in a collate function or a transform.

    statuses: the manifest statuses to keep; the default keeps frames with a
    usable label ("ok"). Pass ("ok", "degenerate", "unexplained",
    "not_converged") for every frame that has label files (the others'
    masks are empty).
    """

    def __init__(self, manifest_csv, statuses=("ok",)):
        self.manifest_csv = str(manifest_csv)
        self.rows = [
            row for row in _fls3d._read_label_manifest(self.manifest_csv)
            if row["status"] in statuses
        ]

    def __len__(self):
        return len(self.rows)

    def __getitem__(self, i):
        if not -len(self.rows) <= i < len(self.rows):
            raise IndexError(f"index {i} out of range ({len(self.rows)} items)")
        row = self.rows[i]
        mask = np.load(row["mask_npy"]) > 0
        return {
            "frame": row["frame"],
            "status": row["status"],
            "image": _fls3d.read_image(row["image"]),
            "elevation": np.load(row["elevation"]),
            "sigma": np.load(row["sigma"]),
            "mask": mask,
        }
