"""tools/header-examples on a header written here: which comment blocks are
examples, and what the generated file makes of them.

    header_examples_test.py TOOL
"""
import os
import subprocess
import sys
import tempfile
import unittest

TOOL = sys.argv.pop(1)

# Lines 1–14. Line 3 is a formula (it names no atlas::: not an example), line
# 6 opens an example, line 9 an `int main` example; line 13 is prose.
HEADER = """\
// A header.
//
//   H = T + V,    T = Σ M_i²/(2I_i)
//
// Example:
//   atlas::Body body{{2, 2, 1}, {1, 0, 0}};
//   atlas::State dxdt;
//
//   int main() {
//     return atlas::kExitResumable;
//   }
//
//   keep the lock until the end
#ifndef X_H_
"""


class HeaderExamples(unittest.TestCase):
    def generate(self):
        with tempfile.TemporaryDirectory() as root:
            os.mkdir(os.path.join(root, "lib"))
            header = os.path.join(root, "lib", "x.h")
            with open(header, "w", encoding="utf-8") as f:
                f.write(HEADER)
            out = os.path.join(root, "gen", "x.cc")
            subprocess.run([TOOL, out, "givens.h", root, header], check=True)
            with open(out, encoding="utf-8") as f:
                return f.read().splitlines()

    def test_the_header_comes_first_then_the_givens(self):
        lines = self.generate()
        includes = [l for l in lines if l.startswith("#include")]
        self.assertEqual(includes, ['#include "lib/x.h"', '#include "givens.h"'])

    def test_examples_become_functions_behind_their_line_numbers(self):
        lines = self.generate()
        first = lines.index("[[maybe_unused]] void Example0() {")
        self.assertEqual(lines[first + 1 : first + 5],
                         ['#line 6 "lib/x.h"', "atlas::Body body{{2, 2, 1}, {1, 0, 0}};",
                          "atlas::State dxdt;", "}"])

    def test_a_main_example_stays_a_function_of_its_own_renamed(self):
        lines = self.generate()
        main = lines.index('#line 9 "lib/x.h"')
        self.assertEqual(lines[main + 1 : main + 4],
                         ["int Example1() {", "  return atlas::kExitResumable;", "}"])

    def test_formulas_and_prose_are_not_examples(self):
        text = "\n".join(self.generate())
        self.assertNotIn("Σ", text)
        self.assertNotIn("keep the lock", text)
        self.assertEqual(text.count("Example"), 2)  # the two blocks that name atlas::

    def test_bad_arguments_exit_2(self):
        run = subprocess.run([TOOL, "only-one"], capture_output=True, text=True)
        self.assertEqual(run.returncode, 2)
        self.assertIn("usage:", run.stderr)


if __name__ == "__main__":
    unittest.main()
