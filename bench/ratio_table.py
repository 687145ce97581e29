#!/usr/bin/python3
"""One ratio table from one run of the benchmarks (`make bench`).

Runs build/bin/atlas_bench on the integrator, indicator, RQA and cell
benchmarks with repetitions, takes the median CPU figures, runs
`atlas plan data/publication.toml`, and prints a Markdown table whose ratios
all come from this same run (the machine is shared: absolute times drift,
ratios measured together hold). BENCHMARKS.md quotes its output.

  /usr/bin/python3 bench/ratio_table.py [--build build] [--repetitions 5] [--plan-cells 16]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

FILTER = ("ClockDependentAdds|PlainOdeintRk4"
          "|BM_Integrator/lie_poisson[246]_one_tangent|BM_Integrator/rk4_one_tangent"
          "|BM_Batched/.*one_tangent|BM_IndicatorEnsemble|BM_RqaTargetRate/10000"
          "|BM_DefaultCell/0|BM_SmallCellLayers|BM_PublicationCell")
LEVELS = ["baseline", "avx2", "avx512"]


def run_benchmarks(binary, repetitions):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as out:
        path = out.name
    cmd = [binary, "--benchmark_filter=" + FILTER,
           "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_report_aggregates_only=true",
           "--benchmark_out_format=json", "--benchmark_out=" + path]
    print("running: " + " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, stdout=sys.stderr)
    with open(path) as f:
        data = json.load(f)
    os.unlink(path)
    medians = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median" or b.get("error_occurred"):
            continue
        medians[b["run_name"]] = b
    return data.get("context", {}), medians


def run_plan(atlas, config, cells):
    cmd = [atlas, "plan", config, "--cells", str(cells), "--threads", "2"]
    print("running: " + " ".join(cmd), file=sys.stderr)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    cpu = float(re.search(r"cpu time\s+([0-9.eE+-]+) s", out).group(1))
    per_cell = float(re.search(r"per cell\s+([0-9.eE+-]+) s", out).group(1))
    return cpu, per_cell


def ns(b):
    return b["ns_per_orbit_step"] if "ns_per_orbit_step" in b else None


def ms(b):
    factor = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
    return b["cpu_time"] * factor


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--plan-cells", type=int, default=16)
    args = parser.parse_args()
    bench = os.path.join(args.build, "bin", "atlas_bench")
    atlas = os.path.join(args.build, "bin", "atlas")
    context, m = run_benchmarks(bench, args.repetitions)
    get = lambda name: m.get(name)

    fair = get("BM_PlainOdeintRk4Array")
    clock = get("BM_ClockDependentAdds")
    ghz = clock["ghz"] if clock else None
    lines = []
    lines.append("Benchmarks: median of %d repetitions, CPU time, one run (%s, %s CPUs, %s MHz)"
                 % (args.repetitions, context.get("host_name", "?"), context.get("num_cpus", "?"),
                    context.get("mhz_per_cpu", "?")))
    if ghz:
        lines.append("Core clock measured in the run (dependent integer adds): %.2f GHz; "
                     "cycles = ns × GHz" % ghz)
    lines.append("")
    lines.append("| what | median | × fair baseline | scalar ÷ batched |")
    lines.append("|---|---:|---:|---:|")
    base = ns(fair) if fair else None

    def step_row(label, b, scalar=None):
        if b is None:
            lines.append("| %s | not run | | |" % label)
            return
        value = ns(b)
        versus = "%.2f" % (value / base) if base else ""
        speedup = "%.1f×" % (scalar / value) if scalar else ""
        cycles = " (%.0f cycles)" % (value * ghz) if ghz else ""
        lines.append("| %s | %.1f ns/orbit-step%s | %s | %s |"
                     % (label, value, cycles, versus, speedup))

    step_row("fair baseline: odeint runge_kutta4, std::array<double, 6>, 1/I precomputed", fair)
    step_row("former baseline: odeint runge_kutta4, std::vector<double>",
             get("BM_PlainOdeintRk4VectorFormer"))
    step_row("rk4, one tangent", get("BM_Integrator/rk4_one_tangent"))
    for order in (2, 4, 6):
        scalar = get("BM_Integrator/lie_poisson%d_one_tangent" % order)
        step_row("lie_poisson%d, one tangent, scalar" % order, scalar)
        for level in LEVELS:
            b = get("BM_Batched/lie_poisson%d_one_tangent_%s" % (order, level))
            if b is not None:
                step_row("lie_poisson%d, one tangent, batched %s (%d lanes)"
                         % (order, level, int(b.get("lanes", 0))), b, ns(scalar) if scalar else None)
    engine_scalar = get("BM_IndicatorEnsemble/-1")
    step_row("indicator engine (MLE, FLI, MEGNO, RQA, energy), 16 orbits, scalar", engine_scalar)
    for k, level in enumerate(LEVELS):
        b = get("BM_IndicatorEnsemble/%d" % k)
        if b is not None:
            step_row("indicator engine, 16 orbits, batched %s" % level, b,
                     ns(engine_scalar) if engine_scalar else None)
    rqa = get("BM_RqaTargetRate/10000")
    if rqa:
        lines.append("| RQA, n = 10⁴, target rate 5 %% (rqa's benchmark) | %.1f ms | | |" % ms(rqa))
    cell = get("BM_DefaultCell/0")
    if cell:
        lines.append("| cell of the default config, every layer | %.1f ms | | |" % ms(cell))
    all_on, indicators_off = get("BM_SmallCellLayers/0"), get("BM_SmallCellLayers/1")
    if all_on and indicators_off:
        ratio = ms(indicators_off) / ms(all_on)
        lines.append("| cell of the small sweep, indicators off ÷ every layer on (target ≤ 1) "
                     "| %.2f%s (%.1f ms ÷ %.1f ms) | | |"
                     % (ratio, "" if ratio <= 1 else ", MISSED", ms(indicators_off), ms(all_on)))
    pub_scalar = get("BM_PublicationCell/0")
    pub_batch = get("BM_PublicationCell/1")
    if pub_scalar:
        lines.append("| cell of data/publication.toml, every layer, scalar | %.1f ms | | |"
                     % ms(pub_scalar))
    if pub_batch:
        speedup = "%.1f×" % (ms(pub_scalar) / ms(pub_batch)) if pub_scalar else ""
        lines.append("| cell of data/publication.toml, every layer, batched | %.1f ms | | %s |"
                     % (ms(pub_batch), speedup))
    config = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                          "publication.toml")
    cpu, per_cell = run_plan(atlas, config, args.plan_cells)
    lines.append("| `atlas plan data/publication.toml` (%d cells timed) | %.0f s CPU, "
                 "%.1f min wall on 2 cores | | |" % (args.plan_cells, cpu, cpu / 2 / 60))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
