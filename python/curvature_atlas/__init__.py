"""Curvature Atlas from Python: heavy rigid-body dynamics on SU(2).

The same library calls as the atlas commands, so the same inputs give the
same bits as `atlas orbit`, `atlas section`, `atlas profile` and `atlas run`:

    >>> import curvature_atlas as ca
    >>> top = ca.Body([2, 2, 1], [1, 0, 0])            # the Kovalevskaya top
    >>> o = ca.orbit(top, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=100)
    >>> o["mle"], o["trajectory"]["gamma"].shape       # NumPy arrays
    >>> s = ca.section(top, energy=1.5, samples=8)    # Poincare section
    >>> p = ca.profile(top, energy="-0.5:3:8")         # f(h), <MLE>(h), onset
    >>> ds = ca.load("out/atlas")                     # a finished result

orbit, section, profile, cell, cell_section, staude_rotations, integrators, schema and
verify_result are the compiled module's (help(ca.orbit) lists their options);
load is here. Every call refuses what the atlas commands refuse (non-finite
numbers, more than 10^9 steps per orbit or 10^14 in all, ...) with a
ValueError carrying the commands' one-line reason, before any step; Ctrl-C
during a computation raises KeyboardInterrupt.
"""
import os

from ._core import (Body, __version__, cell, cell_section, integrators, orbit, profile, schema,
                    section, staude_rotations, verify_result)

__all__ = ["Body", "cell", "cell_section", "integrators", "load", "orbit", "profile", "schema",
           "section", "staude_rotations", "verify_result", "__version__"]


def load(directory):
    """A finished result (the directory of `atlas run`) as an xarray Dataset.

    The result is verified first as `atlas render` verifies it
    (verify_result: the manifest, its config and hash, the size and digest
    of every file): a truncated atlas.csv, an edited atlas.nc or a shard's
    directory raises ValueError with the one-line reason. Then DIR/atlas.nc
    opens as an xarray Dataset (dimensions panel, y, x, sample, component;
    CF metadata). xarray is required (Debian: python3-xarray and
    python3-netcdf4); without it, ImportError.
    """
    verify_result(directory)
    try:
        import xarray
    except ImportError as e:
        raise ImportError("curvature_atlas.load needs xarray to open atlas.nc: install "
                          "python3-xarray and python3-netcdf4 (Debian) or pip's xarray and "
                          "netCDF4") from e
    return xarray.open_dataset(os.path.join(directory, "atlas.nc"))
