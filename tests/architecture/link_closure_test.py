"""The layering of the libraries, read from their link closures.

    link_closure_test.py CLOSURES

CLOSURES is written by tests/architecture/CMakeLists.txt at configure time:
one line `target: dep dep …` per library, every target it links directly or
through others. Each rule below names what a library must not reach.
"""

import sys
import unittest

# Nothing threads or spreads over ranks below the engine; the figures and
# the Python module read and draw results and run no sweep.
SCHEDULING = {"OpenMP::OpenMP_CXX", "MPI::MPI_CXX", "atlas_sweep_engine"}
ABOVE = {
    "atlas_files": {"atlas_core", "atlas_sweep_config", "atlas_sweep_results",
                    "atlas_sweep_evaluation", "atlas_sweep_engine", "atlas_draw", "atlas_figures"},
    # Names only: it links nothing of ours.
    "atlas_figure_spec": {"atlas_files", "atlas_core", "atlas_sweep_config", "atlas_sweep_results",
                          "atlas_sweep_evaluation", "atlas_sweep_engine", "atlas_draw",
                          "atlas_figures"},
    "atlas_core": {"atlas_sweep_config", "atlas_sweep_results", "atlas_sweep_evaluation",
                   "atlas_sweep_engine", "atlas_draw", "atlas_figures"},
    "atlas_sweep_config": {"atlas_sweep_results", "atlas_sweep_evaluation"} | SCHEDULING,
    "atlas_sweep_results": {"atlas_sweep_evaluation"} | SCHEDULING,
    "atlas_sweep_evaluation": SCHEDULING,
    # The drawing layer knows no physics.
    "atlas_draw": {"atlas_core", "atlas_sweep_config", "atlas_sweep_results",
                   "atlas_sweep_evaluation"} | SCHEDULING,
    "atlas_figures": SCHEDULING,
    "atlas_python": SCHEDULING,
}


def read_closures(path):
    closures = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            target, _, deps = line.partition(":")
            closures[target.strip()] = set(deps.split())
    return closures


class LinkClosures(unittest.TestCase):
    def test_each_library_reaches_nothing_above_it(self):
        closures = read_closures(sys.argv[1])
        # The libraries every build has; draw, figures and python only where built.
        for required in ("atlas_files", "atlas_figure_spec", "atlas_core", "atlas_sweep_config",
                         "atlas_sweep_results", "atlas_sweep_evaluation", "atlas_sweep_engine"):
            self.assertIn(required, closures)
        for target, forbidden in ABOVE.items():
            if target in closures:
                with self.subTest(target=target):
                    self.assertEqual(closures[target] & forbidden, set())

    def test_the_engine_is_where_the_scheduling_is(self):
        # The rules above would pass vacuously if the closure missed private
        # links: the engine links OpenMP privately, so its closure has it.
        closures = read_closures(sys.argv[1])
        self.assertIn("OpenMP::OpenMP_CXX", closures["atlas_sweep_engine"])
        self.assertIn("atlas_sweep_config", closures["atlas_sweep_engine"])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
