#!/usr/bin/python3
"""Runs the README's Python session as printed, then checks what it shows.

  readme_session.py README.md

The session is the ```python block of the section "## Python" that imports
curvature_atlas. It is executed line by line as a user pastes it (with
curvature_atlas on PYTHONPATH); then the names it leaves must hold what its
comments promise: o's MLE a finite number, its trajectory's gamma an (n, 3)
NumPy array with n > 1, the MEGNO series a NumPy array, and s's crossings'
gamma an (n, 3) array with Gamma_3 = 0 at every crossing (to round-off).
"""
import math
import re
import sys

import numpy as np


def session(readme):
    text = open(readme, encoding="utf-8").read()
    python = text[text.index("\n## Python\n"):]
    match = re.search(r"```python\n(.*?)```", python, re.S)
    if match is None or "import curvature_atlas" not in match.group(1):
        sys.exit("readme_session: no Python session under '## Python' in " + readme)
    return match.group(1)


def main():
    code = session(sys.argv[1])
    names = {}
    exec(compile(code, "README.md session", "exec"), names)
    o, s = names["o"], names["s"]
    assert math.isfinite(o["mle"]), o["mle"]
    gamma = o["trajectory"]["gamma"]
    assert isinstance(gamma, np.ndarray) and gamma.ndim == 2 and gamma.shape[1] == 3, gamma.shape
    assert gamma.shape[0] > 1
    assert isinstance(o["series"]["megno"], np.ndarray)
    crossings = s["crossings"]["gamma"]
    assert crossings.ndim == 2 and crossings.shape[1] == 3 and crossings.shape[0] > 0
    assert np.max(np.abs(crossings[:, 2])) < 1e-15
    lines = [l for l in code.splitlines() if l.strip() and not l.lstrip().startswith("#")]
    print(f"README session: {len(lines)} lines ran; {crossings.shape[0]} crossings: ok")


if __name__ == "__main__":
    main()
