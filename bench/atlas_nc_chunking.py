#!/usr/bin/python3
"""How the chunking of atlas.nc serves its two typical reads, in one run.

  atlas_nc_chunking.py DIR [REPEATS]

DIR holds a finished result (its atlas.nc is the baseline, as the sweep
writes it). The script rewrites that atlas.nc with other chunk layouts
(netCDF4-python, the same deflate level 4 and shuffle; values and attributes
copied) and, for each layout, reports the file size and the median over
REPEATS (default 15) of two reads, each in a fresh xr.open_dataset:
  layer: one per-cell variable on one panel, ds.mle_mean.sel(panel=0).values
  cell:  every per-sample variable of one cell, ds[sample vars].isel(panel=1,
         y=ny // 2, x=nx // 2).load()
Layouts (dimensions panel, y, x[, sample][, component]):
  as-written  the sweep's: whole rows of x of one panel, as many as fit in
              2^20 values (a whole panel for any grid below ~1000 x 1000)
  panel       a whole panel per chunk, rewritten (the control: as-written
              rewritten by this script, for grids below 2^20 values a panel)
  row         one row of x of one panel per chunk
  tile16      16 x 16 cells of one panel per chunk
  contiguous  no chunks, no compression
Run it with Debian's python3-xarray and python3-netcdf4. Prints a table.
"""
import os
import statistics
import sys
import time

import netCDF4
import xarray as xr


def chunks_for(layout, variable):
    dims = variable.dimensions
    if layout == "contiguous" or dims[:3] != ("panel", "y", "x"):
        return None
    shape = dict(zip(dims, variable.shape))
    if layout == "panel":
        grid = [1, shape["y"], shape["x"]]
    elif layout == "row":
        grid = [1, 1, shape["x"]]
    elif layout == "tile16":
        grid = [1, min(16, shape["y"]), min(16, shape["x"])]
    else:
        raise ValueError(layout)
    return grid + [shape[d] for d in dims[3:]]


def rewrite(source, target, layout):
    with netCDF4.Dataset(source) as src, netCDF4.Dataset(target, "w", format="NETCDF4") as dst:
        dst.setncatts({a: src.getncattr(a) for a in src.ncattrs()})
        for name, dim in src.dimensions.items():
            dst.createDimension(name, len(dim))
        for name, var in src.variables.items():
            chunks = chunks_for(layout, var)
            compressed = layout != "contiguous"
            attrs = {a: var.getncattr(a) for a in var.ncattrs()}
            fill = attrs.pop("_FillValue", None)
            out = dst.createVariable(name, var.datatype, var.dimensions, zlib=compressed,
                                     complevel=4, shuffle=compressed, fill_value=fill,
                                     contiguous=chunks is None and not compressed,
                                     chunksizes=chunks)
            out.setncatts(attrs)
            var.set_auto_maskandscale(False)
            out.set_auto_maskandscale(False)
            out[...] = var[...]


def median_seconds(path, read, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        with xr.open_dataset(path) as ds:
            read(ds)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    directory = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    baseline = os.path.join(directory, "atlas.nc")
    with xr.open_dataset(baseline) as ds:
        sample_vars = [v for v in ds.data_vars if "sample" in ds[v].dims]
        nx, ny = ds.sizes["x"], ds.sizes["y"]
        shape = dict(ds.sizes)

    def layer(ds):
        ds.mle_mean.sel(panel=0).values

    def cell(ds):
        ds[sample_vars].isel(panel=1, y=ny // 2, x=nx // 2).load()

    files = {"as-written": baseline}
    for layout in ("panel", "row", "tile16", "contiguous"):
        files[layout] = os.path.join(directory, f"chunking-{layout}.nc")
        rewrite(baseline, files[layout], layout)
    print(f"atlas.nc of {directory}: {shape}, median of {repeats} reads")
    print(f"{'layout':<12} {'size MiB':>9} {'layer ms':>9} {'cell ms':>9}")
    for layout, path in files.items():
        size = os.path.getsize(path) / 2**20
        print(f"{layout:<12} {size:9.2f} {1e3 * median_seconds(path, layer, repeats):9.2f} "
              f"{1e3 * median_seconds(path, cell, repeats):9.2f}")
    for layout, path in files.items():
        if path != baseline:
            os.remove(path)


if __name__ == "__main__":
    main()
