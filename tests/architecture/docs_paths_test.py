"""Every file and folder docs/architecture.md names exists.

    docs_paths_test.py SOURCE_DIR

The page's recipes say which files a new indicator, integrator, column,
output format or sweep axis touches; a path that a move or a rename left
behind fails here instead of misleading the next reader.
"""

import os
import re
import sys
import unittest

# A code span that is a path: no spaces, a slash, and a file name with an
# extension or a folder ending in "/" (`sweep/config/`, `core/indicators.h`).
PATH = re.compile(r"`([A-Za-z0-9_.-]+(?:/[A-Za-z0-9_.-]+)*/(?:[A-Za-z0-9_-]+\.[a-z]+)?)`")


class ArchitecturePage(unittest.TestCase):
    def test_every_named_path_exists(self):
        root = sys.argv[1]
        with open(os.path.join(root, "docs", "architecture.md"), encoding="utf-8") as f:
            text = f.read()
        # DIR/… is a place in a result directory, not in the source.
        paths = sorted(p for p in set(PATH.findall(text)) if not p.startswith("DIR/"))
        # The page names the layers' folders and the recipes' files: dozens
        # of paths, so an empty match means the pattern, not the page, broke.
        self.assertGreater(len(paths), 30)
        missing = [p for p in paths if not os.path.exists(os.path.join(root, p))]
        self.assertEqual(missing, [])

    def test_the_pattern_takes_paths_and_leaves_other_code(self):
        spans = "`core/indicators.h` `sweep/config/` `atlas run` `DIR/tiles/tile-N.bin` `--resume`"
        self.assertEqual(PATH.findall(spans),
                         ["core/indicators.h", "sweep/config/", "DIR/tiles/tile-N.bin"])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
