"""Curvature Atlas from Python: heavy rigid-body dynamics on SU(2).

The same library calls as the atlas commands, so the same inputs give the
same bits as `atlas orbit`, `atlas section` and `atlas run`:

    >>> import curvature_atlas as ca
    >>> top = ca.Body([2, 2, 1], [1, 0, 0])            # the Kovalevskaya top
    >>> o = ca.orbit(top, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=100)
    >>> o["mle"], o["trajectory"]["gamma"].shape       # NumPy arrays
    >>> s = ca.section(top, energy=1.5, samples=8)    # Poincare section
    >>> ds = ca.load("out/atlas")                     # a finished result

orbit, section, cell, cell_section, staude_rotations, integrators and schema
are the compiled module's (help(ca.orbit) lists their options); load is here.
"""
import csv
import os

from ._core import (Body, __version__, cell, cell_section, integrators, orbit, schema, section,
                    staude_rotations)

__all__ = ["Body", "cell", "cell_section", "integrators", "load", "orbit", "schema", "section",
           "staude_rotations", "__version__"]


def load(directory):
    """A finished result (the directory of `atlas run`).

    With xarray installed: DIR/atlas.nc as an xarray Dataset (dimensions
    panel, y, x, sample, component; CF metadata). Without it, or without
    atlas.nc: DIR/atlas.csv as a dict of NumPy arrays, one per column
    (numbers as float64, the regime and status columns as strings).
    """
    nc = os.path.join(directory, "atlas.nc")
    if os.path.exists(nc):
        try:
            import xarray
        except ImportError:
            xarray = None
        if xarray is not None:
            return xarray.open_dataset(nc)
    path = os.path.join(directory, "atlas.csv")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{directory}: neither atlas.nc nor atlas.csv")
    import numpy as np
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no cells")
    out = {}
    for name in rows[0]:
        values = [row[name] for row in rows]
        try:
            out[name] = np.array([float(v) for v in values])
        except ValueError:
            out[name] = np.array(values)
    return out
