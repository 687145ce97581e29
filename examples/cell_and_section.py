#!/usr/bin/python3
"""From the atlas to one cell and its Poincare section, in Python.

A notebook in script form: each block is a cell you would run in Jupyter.
It recomputes one cell of the default atlas (the Kovalevskaya point
x = I2/I1 = 1, y = I3/I1 = 0.5 of the mu = e1 panel), shows that the module
gives the cell's very values, then computes the section of the cell's orbits
and the convergence of one orbit's indicators.

  PYTHONPATH=build/python /usr/bin/python3 examples/cell_and_section.py [OUT_DIR]

writes OUT_DIR/section.csv (one row per crossing) and, with matplotlib,
OUT_DIR/section.png. Fewer and shorter orbits than the atlas's keep it to
seconds: pass --full for the atlas's own settings.
"""
import os
import sys

import numpy as np

import curvature_atlas as ca

args = [a for a in sys.argv[1:] if not a.startswith("--")]
out = args[0] if args else "."
os.makedirs(out, exist_ok=True)
# The default atlas, with fewer samples and a shorter T unless --full.
settings = [] if "--full" in sys.argv else ["ensemble.samples=3", "integration.time=40"]

# %% The cell: the default grid has x = 1 at i = 9 and y = 0.5 at j = 9.
panel, i, j = 0, 9, 9
cell = ca.cell(panel, i, j, set=settings)
v = cell["values"]
print(f"cell x = {v['x']:g}, y = {v['y']:g}: regime {v['regime']}, status {v['status']}")
print(f"  mle_mean {v['mle_mean']:.4g}, megno_mean {v['megno_mean']:.4g}, "
      f"chaotic_fraction {v['chaotic_fraction']:g}")
# The Kovalevskaya top is integrable: every orbit is regular. Its finite-time
# MLE decays only as ~ ln(T)/T, so at a short T some samples may still lie
# above the chaos threshold (0.1) and the fraction is not 0; MEGNO, near 2,
# already says regular. With --full (the atlas's T) the fraction is 0.
T = cell["integration"]["time"]
print(f"  (T = {T:g}: ln(T)/T = {np.log(T) / T:.3f})")
# The same row `atlas run` writes to atlas.csv, byte for byte:
print("  atlas.csv row:", cell["csv_row"][:72], "...")

# %% One of its orbits, again with the orbit call: the same MLE, bit for bit.
s0 = cell["samples"]
body = ca.Body([1.0, v["x"], v["y"]], v["mu"])
o = ca.orbit(body, s0["omega_0"][0], s0["gamma_0"][0], **cell["integration"],
             indicators="mle,fli,megno,rqa")
assert o["mle"] == s0["sample_mle"][0], (o["mle"], s0["sample_mle"][0])
print(f"sample 0 again: mle {o['mle']:.6g} (the cell's {s0['sample_mle'][0]:.6g})")

# %% Convergence of its indicators, one value per renormalisation.
series = o["series"]
for k in range(0, len(series["t"]), max(1, len(series["t"]) // 5)):
    print(f"  t = {series['t'][k]:6.1f}  mle {series['mle'][k]:.4f}  "
          f"fli {series['fli'][k]:.3f}  megno {series['megno'][k]:.3f}")

# %% The Poincare section Gamma_3 = 0 (Gamma_3 increasing) of the cell's orbits.
section = ca.cell_section(panel, i, j, set=settings)
c = section["crossings"]
print(f"section: {len(c['t'])} crossings of {len(section['orbits'])} orbits")
mles = np.array([orbit["mle"] for orbit in section["orbits"]])
assert np.array_equal(mles, s0["sample_mle"]), "the section's orbits are the cell's"
with open(os.path.join(out, "section.csv"), "w") as f:
    f.write(section["csv"])

# %% A figure, if matplotlib is there: Gamma_1 against Gamma_2 at the crossings,
# one colour per orbit by its MLE.
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: section.csv only")
else:
    fig, ax = plt.subplots(figsize=(5, 5))
    colour = mles[c["sample"]]
    points = ax.scatter(c["gamma"][:, 0], c["gamma"][:, 1], c=colour, s=2, cmap="viridis")
    fig.colorbar(points, label="MLE of the orbit")
    ax.set_xlabel("Γ₁")
    ax.set_ylabel("Γ₂")
    ax.set_title(f"Γ₃ = 0 section, I = (1, {v['x']:g}, {v['y']:g}), h = 1.5")
    fig.savefig(os.path.join(out, "section.png"), dpi=150)
print("wrote", os.path.join(out, "section.csv"))
