"""The Python module against the commands: same inputs, same bits.

Run by ctest with PYTHONPATH at the build tree's python/ and ATLAS the atlas
binary (tests/CMakeLists.txt); by hand:

  PYTHONPATH=build/python ATLAS=build/bin/atlas /usr/bin/python3 -m unittest \
      discover -s tests/python
"""
import csv
import io
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

import curvature_atlas as ca

ATLAS = os.environ.get("ATLAS", "build/bin/atlas")


def run(*args):
    return subprocess.run([ATLAS, *args], check=True, capture_output=True, text=True).stdout


def joined(v):
    return ",".join(repr(float(x)) for x in v)


# A tiny sweep: 2 x 2 cells of one panel, 2 samples, T = 20 (a few seconds).
SWEEP = ["--set", "grid.nx=2", "--set", "grid.ny=2", "--set", "ensemble.samples=2",
         "--set", "integration.time=20", "--set", "sweep.tile=1", "--set", "body.mu=[[0,0,1]]"]


class OrbitTest(unittest.TestCase):
    CASES = [
        # (inertia, mu, omega, gamma, time, integrator, indicators)
        ([2, 2, 1], [1, 0, 0], [0.3, 0.2, 0.5], [0.6, 0, 0.8], 50, "lie_poisson4", "all"),
        ([1, 2, 3], [1, 1, 1], [0.5, 0.3, 0.8], [0.3, 0.5, -0.8], 40, "dopri5", "all,gali"),
        ([1, 1, 1.5], [0, 0, 1], [0.2, 0.1, 1.0], [0.1, 0.2, 0.97], 30, "lie_poisson6",
         "mle,megno"),
    ]

    def test_reproduces_atlas_orbit_json_exactly(self):
        for inertia, mu, omega, gamma, time, integrator, indicators in self.CASES:
            with self.subTest(integrator=integrator):
                body = ca.Body(inertia, mu)
                o = ca.orbit(body, omega, gamma, time=time, integrator=integrator,
                             indicators=indicators)
                text = run("orbit", "--inertia", joined(inertia), "--mu", joined(mu),
                           "--omega", joined(omega), "--gamma", joined(gamma), "--time",
                           repr(float(time)), "--integrator", integrator, "--indicators",
                           indicators, "--json")
                # The same object, every number the same double (the
                # command adds its version).
                want = json.loads(text)
                want.pop("version", None)
                self.assertEqual(json.loads(o["json"]), want)
                # And the module's own fields carry those doubles.
                for name in ("mle", "fli", "megno"):
                    self.assertEqual(o[name], want[name], name)
                np.testing.assert_array_equal(o["final_state"]["omega"],
                                              want["final_state"]["omega"])
                np.testing.assert_array_equal(o["final_state"]["gamma"],
                                              want["final_state"]["gamma"])
                if want["lyapunov_spectrum"] is not None:
                    np.testing.assert_array_equal(o["lyapunov_spectrum"],
                                                  want["lyapunov_spectrum"])
                # The dicts of GALI and RQA are those of the command, every
                # field (rte included) the same double.
                self.assertEqual(o["gali"], want["gali"])
                self.assertEqual(o["rqa"], want["rqa"])

    def test_trajectory_and_series(self):
        body = ca.Body([2, 2, 1], [1, 0, 0])
        o = ca.orbit(body, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=10, dt=0.01)
        tr = o["trajectory"]
        # x0 and the N = T/dt = 1000 accepted steps of lie_poisson4.
        self.assertEqual(tr["t"].shape, (1001,))
        self.assertEqual(tr["omega"].shape, (1001, 3))
        self.assertEqual(tr["t"][0], 0.0)
        self.assertAlmostEqual(tr["t"][-1], 10.0, places=12)
        # The last step is the final state, bit for bit.
        np.testing.assert_array_equal(tr["omega"][-1], o["final_state"]["omega"])
        np.testing.assert_array_equal(tr["gamma"][-1], o["final_state"]["gamma"])
        # |Gamma| = 1 is a Casimir: kept to round-off along the whole trajectory.
        self.assertLess(np.max(np.abs(np.linalg.norm(tr["gamma"], axis=1) - 1)), 1e-13)
        # Thinned: every 10th step, the same states.
        thin = ca.orbit(body, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=10, trajectory_every=10)
        np.testing.assert_array_equal(thin["trajectory"]["gamma"], tr["gamma"][::10])
        # Series: one entry per renormalisation (tau = 1) up to T; its last
        # entries are the reported values.
        s = o["series"]
        self.assertEqual(s["t"].shape, (10,))
        self.assertEqual(s["mle"][-1], o["mle"])
        self.assertEqual(s["fli"][-1], o["fli"])
        self.assertEqual(s["megno"][-1], o["megno"])
        self.assertTrue(np.all(np.isnan(s["gali"])))  # not asked for

    def test_bad_input_is_a_value_error(self):
        body = ca.Body([1, 2, 3], [0, 0, 1])
        with self.assertRaisesRegex(ValueError, "unknown indicator"):
            ca.orbit(body, [1, 0, 0], [0, 0, 1], indicators="lyap")
        with self.assertRaisesRegex(ValueError, "integrator"):
            ca.orbit(body, [1, 0, 0], [0, 0, 1], integrator="euler")
        with self.assertRaisesRegex(ValueError, "body"):
            ca.Body([1, -2, 3])


class SectionTest(unittest.TestCase):
    def test_reproduces_atlas_section_csv_exactly(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "section.csv")
            run("section", "--inertia", "2,2,1", "--mu", "1,0,0", "--energy", "1.5",
                "--samples", "3", "--time", "60", "--csv", path)
            with open(path) as f:
                text = f.read()
        s = ca.section(ca.Body([2, 2, 1], [1, 0, 0]), energy=1.5, samples=3, time=60)
        self.assertEqual(s["csv"], text)
        rows = list(csv.DictReader(io.StringIO(text)))
        c = s["crossings"]
        self.assertEqual(len(rows), len(c["t"]))
        self.assertGreater(len(rows), 0)
        for k, row in enumerate(rows):
            self.assertEqual(float(row["t"]), c["t"][k])
            for m in range(3):
                self.assertEqual(float(row[f"omega_{m + 1}"]), c["omega"][k, m])
                self.assertEqual(float(row[f"gamma_{m + 1}"]), c["gamma"][k, m])
        # On the plane Gamma_3 = 0 to round-off.
        self.assertLess(np.max(np.abs(c["gamma"][:, 2])), 1e-14)

    def test_on_one_leaf_reproduces_atlas_section_area(self):
        # --area and area= draw the same orbits on the leaf <I omega, gamma> = 0.3:
        # the same CSV text, and every orbit's area is 0.3 to round-off.
        body = ["--inertia", "1,1.6,2.3", "--mu", "0.3,0.2,0.9", "--energy", "0.5"]
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "section.csv")
            run("section", *body, "--samples", "3", "--time", "60", "--area", "0.3",
                "--csv", path)
            with open(path) as f:
                text = f.read()
        top = ca.Body([1, 1.6, 2.3], [0.3, 0.2, 0.9])
        s = ca.section(top, energy=0.5, samples=3, time=60, area=0.3)
        self.assertEqual(s["csv"], text)
        self.assertNotEqual(ca.section(top, energy=0.5, samples=3, time=60)["csv"], text)
        inertia = np.array([1, 1.6, 2.3])
        for orbit in s["orbits"]:
            omega, gamma = orbit["initial_state"]["omega"], orbit["initial_state"]["gamma"]
            self.assertLess(abs(np.dot(inertia * omega, gamma) - 0.3), 1e-14)


class StaudeTest(unittest.TestCase):
    def test_rotations_are_those_of_atlas_balance(self):
        body = ca.Body([1, 1.6, 2.3], [0.3, 0.2, 0.9])
        rotations = ca.staude_rotations(body, 1.0)
        want = json.loads(run("balance", "--inertia", "1,1.6,2.3", "--mu", "0.3,0.2,0.9",
                              "--energy", "1.0", "--json"))
        self.assertGreater(len(rotations), 0)
        # atlas balance lists the Staude rotations at H = h first, in order.
        for r, s in zip(rotations, want["solutions"]):
            np.testing.assert_array_equal(r["omega"], s["omega"])
            np.testing.assert_array_equal(r["gamma"], s["gamma"])
            self.assertAlmostEqual(r["energy"], 1.0, places=10)


class CellTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp()
        cls.out = os.path.join(cls.tmp, "atlas")
        run("run", "--out", cls.out, "--threads", "1", "--no-render", *SWEEP)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_cell_is_its_row_of_atlas_csv(self):
        with open(os.path.join(self.out, "atlas.csv")) as f:
            lines = f.read().splitlines()
        sets = [s for s in SWEEP if s != "--set"]
        for panel, i, j in ((0, 0, 0), (0, 1, 1)):
            with self.subTest(i=i, j=j):
                c = ca.cell(panel, i, j, set=sets)
                self.assertEqual(c["csv_header"], lines[0])
                row = lines[1 + j * 2 + i]  # rows in (panel, j, i) order, nx = 2
                self.assertEqual(c["csv_row"], row)
                values = dict(zip(lines[0].split(","), row.split(",")))
                self.assertEqual(c["values"]["mle_mean"], float(values["mle_mean"]))
                self.assertEqual(c["samples"]["sample_mle"].shape, (2,))
                # integration.time=20 from SWEEP; integrator and dt the defaults.
                self.assertEqual(c["integration"]["time"], 20.0)
                self.assertEqual(c["integration"]["integrator"], "lie_poisson6")
                self.assertEqual(c["integration"]["dt"], 0.05)

    def test_load_gives_the_verified_xarray_dataset(self):
        import xarray
        ds = ca.load(self.out)
        self.assertIsInstance(ds, xarray.Dataset)
        c = ca.cell(0, 1, 0, set=[s for s in SWEEP if s != "--set"])
        self.assertEqual(float(ds.mle_mean.isel(panel=0, y=0, x=1)), c["values"]["mle_mean"])
        np.testing.assert_array_equal(ds.sample_mle.isel(panel=0, y=0, x=1).values,
                                      c["samples"]["sample_mle"])
        ds.close()
        # verify_result is what load checks: the manifest's config and hash.
        verified = ca.verify_result(self.out)
        self.assertEqual(verified["cells"], 4)  # 1 panel x 2 x 2 (SWEEP)
        with open(os.path.join(self.out, "manifest.json")) as f:
            self.assertEqual(verified["config_hash"], json.load(f)["config_hash"])

    def test_an_opt_in_layer_is_there_only_when_on(self):
        # The result (the default layers) holds no OFLI or GALI column: load
        # has no such variable, cell() no such value, schema() says opt-in.
        sets = [s for s in SWEEP if s != "--set"]
        ds = ca.load(self.out)
        self.assertNotIn("ofli_mean", ds)
        self.assertNotIn("sample_gali", ds)
        ds.close()
        self.assertNotIn("ofli_mean", ca.cell(0, 1, 1, set=sets)["values"])
        on = ca.cell(0, 1, 1, set=sets + ["layers.ofli=true"])
        self.assertIn("ofli_mean", on["csv_header"].split(","))
        self.assertEqual(on["samples"]["sample_ofli"].shape, (2,))  # 2 samples (SWEEP)
        # The cell's mean of its two ok samples' OFLI, summed in sample order.
        self.assertEqual(on["values"]["ofli_mean"],
                         (on["samples"]["sample_ofli"][0] + on["samples"]["sample_ofli"][1]) / 2)
        opt_in = {c["name"] for c in ca.schema() if c["opt_in"]}
        self.assertIn("sample_ofli", opt_in)
        self.assertIn("gali_aligned_fraction", opt_in)
        self.assertNotIn("mle_mean", opt_in)

    def copy_of_result(self, tmp):
        copy = os.path.join(tmp, "copy")
        shutil.copytree(self.out, copy)
        return copy

    def test_load_refuses_what_render_refuses(self):
        with tempfile.TemporaryDirectory() as tmp:
            copy = self.copy_of_result(tmp)
            path = os.path.join(copy, "atlas.csv")
            with open(path, "r+b") as f:  # truncated: its last byte gone
                f.truncate(os.path.getsize(path) - 1)
            with self.assertRaisesRegex(ValueError, r"atlas\.csv"):
                ca.load(copy)
        with tempfile.TemporaryDirectory() as tmp:
            copy = self.copy_of_result(tmp)
            path = os.path.join(copy, "atlas.nc")
            with open(path, "r+b") as f:  # edited: one byte in the middle flipped
                f.seek(os.path.getsize(path) // 2)
                byte = f.read(1)
                f.seek(-1, os.SEEK_CUR)
                f.write(bytes([byte[0] ^ 0xFF]))
            with self.assertRaisesRegex(ValueError, r"atlas\.nc"):
                ca.load(copy)
        with tempfile.TemporaryDirectory() as tmp:
            shard = os.path.join(tmp, "shard")
            run("run", "--out", shard, "--threads", "1", "--no-render", "--shard", "1/2", *SWEEP)
            with self.assertRaisesRegex(ValueError, "not a finished result"):
                ca.load(shard)
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaisesRegex(ValueError, "manifest.json: missing"):
                ca.load(tmp)

    def test_load_without_xarray_names_the_package(self):
        import sys
        saved = sys.modules.get("xarray")
        sys.modules["xarray"] = None  # `import xarray` now raises ImportError
        try:
            with self.assertRaisesRegex(ImportError, "python3-xarray"):
                ca.load(self.out)
        finally:
            if saved is None:
                del sys.modules["xarray"]
            else:
                sys.modules["xarray"] = saved

    def test_cell_section_has_the_cells_mles(self):
        sets = [s for s in SWEEP if s != "--set"]
        c = ca.cell(0, 1, 1, set=sets)
        s = ca.cell_section(0, 1, 1, set=sets)
        mles = np.array([o["mle"] for o in s["orbits"]])
        np.testing.assert_array_equal(mles, c["samples"]["sample_mle"])


def cli_error(*args):
    """The one-line refusal of `atlas ARGS`, without its "atlas: error: "."""
    r = subprocess.run([ATLAS, *args], capture_output=True, text=True)
    assert r.returncode != 0 and r.stdout == "", (args, r)
    assert r.stderr.startswith("atlas: error: ") and r.stderr.count("\n") == 1, r.stderr
    return r.stderr[len("atlas: error: "):-1]


class ProfileTest(unittest.TestCase):
    # An energy axis of three relative slices on a panel with |mu| = 2 (h = -1.8, 1, 10).
    ENERGY = ["grid.nx=3", "grid.ny=2", "ensemble.samples=4", "integration.time=20",
              "body.mu=[[1.0, 0.0, 0.0], [0.0, 0.0, 2.0]]", "ensemble.energy_relative=true",
              "ensemble.energy=[0.1, 1.5, 6.0]"]

    def same(self, a, b, what):
        """Equal bits, NaN (a JSON null) equal to NaN."""
        a = np.array([np.nan if v is None else v for v in a], dtype=np.float64)
        b = np.array([np.nan if v is None else v for v in b], dtype=np.float64)
        self.assertEqual(a.tobytes(), b.tobytes(), what)

    def test_profile_is_atlas_profile_json_bit_for_bit(self):
        body = ca.Body([1, 1.75, 0.75], [1, 0, 0])
        p = ca.profile(body, energy="0.1:10:4", spacing="log", relative=True, samples=4,
                       time=20, cell=(2, 1), panel=1, seed=3)
        j = json.loads(run("profile", "--inertia", "1,1.75,0.75", "--mu", "1,0,0", "--energy",
                           "0.1:10:4", "--spacing", "log", "--relative", "--samples", "4",
                           "--time", "20", "--cell", "2,1", "--panel", "1", "--seed", "3",
                           "--json"))
        self.assertEqual(json.loads(p["json"]), j)
        for name in ("energy", "energy_value", "chaotic_fraction", "chaotic_fraction_lower",
                     "chaotic_fraction_upper", "mle_mean", "mle_mean_lower", "mle_mean_upper",
                     "n_staude", "n_staude_stable", "n_ok", "n_blowup", "energy_drift_max"):
            self.same(p[name], j[name], name)
        self.assertEqual(p["onset"]["status"], j["onset"]["status"])
        self.same([p["onset"]["energy"]], [j["onset"]["energy"]], "onset")

    def test_profile_of_a_cell_is_ca_cell_at_every_slice(self):
        # Cell (panel 1, i 2, j 1): its body I1 (1, x, y) as the grid has it (I1 = 1).
        slices = [ca.cell(1, 2, 1, set=self.ENERGY, energy=e)["values"] for e in range(3)]
        x, y = slices[0]["x"], slices[0]["y"]
        p = ca.profile(ca.Body([1.0, x, y], list(slices[0]["mu"])), set=self.ENERGY,
                       cell=(2, 1), panel=1)
        self.assertTrue(p["relative"])  # the config's axis, as it reads it
        for name in ("chaotic_fraction", "chaotic_fraction_lower", "chaotic_fraction_upper",
                     "mle_mean", "mle_mean_lower", "mle_mean_upper", "n_staude",
                     "n_staude_stable", "n_ok", "n_blowup", "energy_drift_max"):
            self.same(p[name], [s[name] for s in slices], name)
        self.same(p["energy"], [s["energy_absolute"] for s in slices], "energy")
        self.assertGreater(min(p["n_ok"]), 0)  # numbers compared, not only NaNs

    def test_bad_energies_are_value_errors(self):
        body = ca.Body([1, 1.75, 0.75], [1, 0, 0])
        with self.assertRaisesRegex(ValueError, "must increase"):
            ca.profile(body, energy=[1.0, 0.5])
        with self.assertRaisesRegex(ValueError, "must exceed -\\|mu\\| = -1"):
            ca.profile(body, energy=[-1.0, 0.5])
        with self.assertRaisesRegex(ValueError, "FROM < TO"):
            ca.profile(body, energy="2:1:3")


class LimitsTest(unittest.TestCase):
    """What the commands refuse, the module refuses with the same line."""

    def assertRefusedAsTheCommand(self, call, *args):
        with self.assertRaises(ValueError) as refused:
            call()
        self.assertEqual(str(refused.exception), cli_error(*args))

    def test_orbit_refuses_what_atlas_orbit_refuses(self):
        body = ca.Body([1, 2, 3], [0, 0, 1])
        nan = float("nan")
        with self.assertRaisesRegex(ValueError, "^omega: must be a number, got nan$"):
            ca.orbit(body, [nan, 0, 0], [0, 0, 1])
        self.assertEqual(cli_error("orbit", "--omega", "nan,0,0"),
                         "--omega: must be a number, got nan")
        with self.assertRaisesRegex(ValueError, "^gamma: must be finite, got inf$"):
            ca.orbit(body, [1, 0, 0], [float("inf"), 0, 1])
        # 10^15 / 0.01 = 10^17 steps, past the 10^9 of one orbit.
        self.assertRefusedAsTheCommand(
            lambda: ca.orbit(body, [1, 0, 0], [0, 0, 1], time=1e15),
            "orbit", "--inertia", "1,2,3", "--mu", "0,0,1", "--time", "1e15")
        # dt = 100 past the end of an orbit of time 1: one step, too few
        # samples for the indicators, and RQA was blamed (OrbitOptions::IsValid
        # now names the step, for both).
        self.assertRefusedAsTheCommand(
            lambda: ca.orbit(body, [1, 0, 0], [0, 0, 1], time=1, dt=100),
            "orbit", "--inertia", "1,2,3", "--mu", "0,0,1", "--time", "1", "--dt", "100")

    def test_body_refuses_non_finite_and_overflowing_moments(self):
        with self.assertRaisesRegex(ValueError, "inertia: must be a number, got nan"):
            ca.Body([float("nan"), 1, 1])
        # Past 10^100 the energy and momenta overflow: the command's line, after "body: ".
        with self.assertRaises(ValueError) as refused:
            ca.Body([1e308] * 3, [0, 0, 1])
        self.assertEqual(str(refused.exception),
                         "body: " + cli_error("orbit", "--inertia", "1e308,1e308,1e308"))

    def test_staude_rotations_refuse_the_starts_atlas_balance_refuses(self):
        # 10^6 starts: past the 10^5 Ceres solves of one search (kMaxBalanceStarts,
        # the one bound of StaudeOptions::IsValid and of atlas balance --starts).
        body = ca.Body([1, 2, 3], [0, 0, 1])
        with self.assertRaisesRegex(
                ValueError, "^num_starts = 1000000 is more than the 100000 of one search$"):
            ca.staude_rotations(body, 1.0, starts=10**6)
        self.assertEqual(
            cli_error("balance", "--inertia", "1,2,3", "--mu", "0,0,1", "--energy", "1",
                      "--starts", "1000000"),
            "balance: starts = 1000000 is more than the 100000 of one search")
        # -1: below the 0 starts (the 1-D count alone) the search allows.
        with self.assertRaisesRegex(ValueError, "^num_starts must be non-negative$"):
            ca.staude_rotations(body, 1.0, starts=-1)

    def test_section_refuses_what_atlas_section_refuses(self):
        top = ca.Body([2, 2, 1], [1, 0, 0])
        # 10^9 samples: past the 2^20 of one ensemble (a sweep cell's).
        self.assertRefusedAsTheCommand(lambda: ca.section(top, samples=10**9),
                                       "section", "--samples", "1000000000")
        # |area| past sqrt(2 (h + |mu|) max I) = sqrt(10): no draw lands.
        self.assertRefusedAsTheCommand(lambda: ca.section(top, area=1e308),
                                       "section", "--area", "1e308")
        self.assertRefusedAsTheCommand(lambda: ca.section(top, time=1e15),
                                       "section", "--time", "1e15")

    def test_trajectory_is_bounded(self):
        body = ca.Body([2, 2, 1], [1, 0, 0])
        # T / dt = 2 x 10^5 steps (T = 2000, dt = 0.01): by default every k-th,
        # k = ceil(2e5 / 1e5) = 2, the same points as trajectory_every=2 asks
        # for; about 10^5 of them (the schedule adds a step where a
        # renormalisation falls between two: 200140 accepted here).
        o = ca.orbit(body, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=2000, dt=0.01, indicators="mle")
        every2 = ca.orbit(body, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=2000, dt=0.01,
                          indicators="mle", trajectory_every=2)
        np.testing.assert_array_equal(o["trajectory"]["t"], every2["trajectory"]["t"])
        self.assertLessEqual(o["trajectory"]["t"].size, 1 + 101000)  # x0 and ~10^5 steps
        # Every step of 2 x 10^7 (T = 2 x 10^5) would be 2 x 10^7 points, past 10^7:
        # refused before the first step.
        with self.assertRaisesRegex(ValueError, "trajectory_every: 1 keeps 2e\\+07 points"):
            ca.orbit(body, [0.3, 0.2, 0.5], [0.6, 0, 0.8], time=2e5, trajectory_every=1)

    def test_ctrl_c_raises_keyboard_interrupt(self):
        import signal
        import threading
        import time
        body = ca.Body([1, 2, 3], [0.3, 0.2, 0.9])
        # SIGINT 0.2 s into an orbit of 10^9 steps (minutes): KeyboardInterrupt
        # within a second, not at the orbit's end.
        timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            ca.orbit(body, [0.5, 0.3, 0.8], [0, 0, 1], time=1e7, indicators="mle")
        self.assertLess(time.monotonic() - start, 5.0)  # a loaded machine's slack
        timer.join()
        timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            ca.section(body, samples=1000, time=1e6)  # 10^8 steps per orbit
        timer.join()


if __name__ == "__main__":
    unittest.main()
