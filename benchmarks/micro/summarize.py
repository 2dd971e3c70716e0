#!/usr/bin/env python3
"""Summarize the micro-benchmarks' Google Benchmark JSON, or check their hot paths.

    summarize.py JSON README    write README (Markdown) from JSON, a run of
                                micro_benchmarks --benchmark_format=json (or
                                --benchmark_out=JSON): one table per contact formulation
                                (time per pair, per evaluated and per active contact point,
                                heap allocations per evaluation, the target and whether
                                the median meets it), the broad phase per element, the
                                other benchmarks, and the machine context of the run.
    summarize.py --check BINARY run BINARY's contact-kernel benchmarks briefly and fail
                                (exit 1) if one of them errs or allocates on its hot path.

Times are CPU times; with --benchmark_repetitions=N the tables give the median and the
minimum over the N repetitions. Python 3 standard library only.
"""

import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

# Targets (issue "micro-benchmarks of every formulation's pair kernel"), in seconds, on
# the time per pair ("pair") or per evaluated contact point ("point").
TARGETS = {
    "BM_PointToPointKernel": ("pair", 0.5e-6, "≤ 0.5 µs per pair"),
    "BM_PointToPointPair": ("pair", 0.5e-6, "≤ 0.5 µs per pair"),
    "BM_LineToLine": ("point", 0.3e-6, "≤ 0.3 µs per Gauss point"),
    "BM_NodeToSurface": ("point", 0.4e-6, "≤ 0.4 µs per slave point"),
}

# (formulation, benchmark family names, what is timed)
FORMULATIONS = [
    ("msms", ["BM_Msms"], "`msms_pair_kernel`: local problem, residual and 24×24 tangent"),
    ("point_to_point", ["BM_PointToPointKernel", "BM_PointToPointPair"],
     "`ptp_pair_kernel` (Kernel); `add_point_to_point_point`, the formulation's evaluation "
     "of the point with its history and its contribution to the contact manager (Pair). "
     "Pair adds the manager's share (`PairEvaluation::add_contribution`, which zeroes "
     "only the pair's own block of the contribution)"),
    ("line_to_line", ["BM_LineToLine"],
     "`LineToLineIntegrator::evaluate`: segmentation, 4 segments × `gauss` Gauss points, "
     "projections, residuals and tangents"),
    ("all_angle", ["BM_AllAngle", "BM_AllAngleBlended"],
     "`AllAnglePairEvaluator::evaluate`: at 1.2 rad only the point part acts (ω = 1); "
     "Blended: the pair turned to 15° (ω = ½), line and point parts"),
    ("node_to_surface", ["BM_NodeToSurface"],
     "`nts_pair_kernel`, A the slave, n_ζ × n_θ slave points"),
    ("building blocks", ["BM_MsmsLocalSolveWarm", "BM_SuperellipsePoint"],
     "the MS-MS local problem alone; one superellipse section point"),
]
BROAD_PHASE = ["BM_BroadPhaseBuild", "BM_BroadPhaseQuery", "BM_BroadPhaseMovedBeyondMarginScaled",
               "BM_BroadPhaseUpdateWeave", "BM_BroadPhaseMovedBeyondMargin"]
# The contact kernels whose timed loop must not allocate (--check).
ALLOCATION_FREE = r"^BM_(Msms|PointToPoint|LineToLine|AllAngle|NodeToSurface)"

UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def family(name):
    return name.split("/")[0]


def runs_by_name(data):
    """run_name -> list of the repetitions' entries (aggregates dropped)."""
    runs = {}
    for entry in data["benchmarks"]:
        if entry.get("run_type", "iteration") != "iteration":
            continue
        runs.setdefault(entry.get("run_name", entry["name"]), []).append(entry)
    return runs


def seconds(entry):
    return entry["cpu_time"] * UNIT_SECONDS[entry["time_unit"]]


def stats(values):
    return statistics.median(values), min(values)


def fmt_time(value):
    if value is None:
        return "–"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if value >= scale:
            return f"{value / scale:.3g} {unit}"
    return f"{value / 1e-9:.3g} ns"


def fmt_pair(pair):
    median, minimum = pair
    return f"{fmt_time(median)} ({fmt_time(minimum)})"


def fmt_count(value):
    if value is None:
        return "–"
    if value < 0:
        return "not counted"
    return f"{value:g}"


def instance_label(name):
    """'BM_LineToLine/warm/gauss:5' -> ('warm', 'gauss:5')."""
    parts = name.split("/")[1:]
    start = parts[0] if parts and parts[0] in ("warm", "cold") else ""
    rest = parts[1:] if start else parts
    return start, " ".join(rest)


def contact_table(runs, families):
    lines = ["| benchmark | start | args | points | active | per pair | per point | per active "
             "| allocs/eval | target | met |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, entries in runs.items():
        if family(name) not in families:
            continue
        first = entries[0]
        if first.get("error_occurred"):
            lines.append(f"| `{name}` | error: {first.get('error_message', '')} |"
                         + " |" * 9)
            continue
        start, args = instance_label(name)
        points = first.get("points")
        active = first.get("active")
        times = [seconds(e) for e in entries]
        per_pair = stats(times)
        per_point = stats([t / points for t in times]) if points else None
        per_active = stats([t / active for t in times]) if active else None
        allocations = max(e.get("allocs_per_eval", -1.0) for e in entries)
        target_text, met = "", ""
        target = TARGETS.get(family(name))
        if target:
            basis, limit, target_text = target
            value = per_pair[0] if basis == "pair" else (per_point[0] if per_point else None)
            met = "–" if value is None else ("yes" if value <= limit else "**no**")
        lines.append(
            f"| `{family(name)}` | {start} | {args} | {fmt_count(points)} | {fmt_count(active)} "
            f"| {fmt_pair(per_pair)} | {fmt_pair(per_point) if per_point else '–'} "
            f"| {fmt_pair(per_active) if per_active else '–'} | {fmt_count(allocations)} "
            f"| {target_text} | {met} |")
    return lines


def broad_phase_table(runs):
    lines = ["| benchmark | elements | candidates | per call | per element | allocs/call |",
             "|---|---|---|---|---|---|"]
    for name, entries in runs.items():
        if family(name) not in BROAD_PHASE:
            continue
        first = entries[0]
        times = [seconds(e) for e in entries]
        elements = first.get("elements")
        per_element = stats([t / elements for t in times]) if elements else None
        lines.append(
            f"| `{name}` | {fmt_count(elements)} | {fmt_count(first.get('candidates'))} "
            f"| {fmt_pair(stats(times))} | {fmt_pair(per_element) if per_element else '–'} "
            f"| {fmt_count(first.get('allocs_per_eval'))} |")
    return lines


def other_table(runs, known):
    lines = ["| benchmark | per iteration |", "|---|---|"]
    for name, entries in runs.items():
        if family(name) in known:
            continue
        lines.append(f"| `{name}` | {fmt_pair(stats([seconds(e) for e in entries]))} |")
    return lines


def context_lines(context):
    keys = ["date", "host_name", "cpu_model", "num_cpus", "mhz_per_cpu", "cpu_scaling_enabled",
            "load_avg", "os", "compiler", "beamcontact_build_type", "beamcontact_version",
            "beamcontact_git_commit", "sanitizers", "allocations_counted",
            "library_build_type"]
    lines = ["| key | value |", "|---|---|"]
    for key in keys:
        if key in context:
            value = context[key]
            if isinstance(value, list):
                value = ", ".join(f"{v:.2f}" if isinstance(v, float) else str(v) for v in value)
            lines.append(f"| {key} | {value} |")
    caches = context.get("caches", [])
    if caches:
        text = ", ".join(f"L{c['level']} {c['type']} {c['size'] // 1024} KiB" for c in caches)
        lines.append(f"| caches | {text} |")
    return lines


def summarize(json_path, readme_path):
    data = json.loads(Path(json_path).read_text())
    context = data["context"]
    runs = runs_by_name(data)
    repetitions = max(len(v) for v in runs.values())
    command = context.get("command", "micro_benchmarks (command not recorded)")
    this = "python3 benchmarks/micro/summarize.py " + " ".join(sys.argv[1:])
    out = [
        "# Micro-benchmarks",
        "",
        "Generated from the run",
        "",
        f"    {command}",
        "",
        "by",
        "",
        f"    {this}",
        "",
        "Never edit by hand: rerun both commands (from the repository root, Release build).",
        "",
        f"Times are CPU times per call: the median over {repetitions} repetitions and, in "
        "parentheses, the minimum (the machine is shared: the minimum is the less "
        "disturbed one). *per point*: the time per evaluated contact point (1 for MS-MS and "
        "point-to-point, the Gauss points or slave points evaluated); *per active*: per "
        "point that carries force; *allocs/eval*: heap allocations per evaluation in the "
        "timed loop (`benchmarks/micro/allocation_counter.hpp`). *met*: the median against "
        "the target. The pair: `benchmarks/micro/benchmark_pair.hpp`; *warm*: from the "
        "previous evaluation's history (a Newton iteration), *cold*: no history.",
        "",
    ]
    known = set(BROAD_PHASE)
    for formulation, families, what in FORMULATIONS:
        known.update(families)
        if not any(family(n) in families for n in runs):
            continue
        out += [f"## {formulation}", "", what + ".", ""]
        out += contact_table(runs, families) + [""]
    if any(family(n) in BROAD_PHASE for n in runs):
        out += ["## Broad phase", "",
                "FCL AABB tree on a weave of fibres (`broad_phase_benchmark.cpp`): *Build* "
                "constructs it (boxes, tree, first candidate list), *Query* updates it for "
                "moved nodes and recomputes the candidates, *MovedBeyondMargin* is the "
                "staleness test; per call and per element.", ""]
        out += broad_phase_table(runs) + [""]
    others = other_table(runs, known)
    if len(others) > 2:
        out += ["## Other benchmarks", ""] + others + [""]
    out += ["## Machine and build", ""] + context_lines(context) + [""]
    Path(readme_path).write_text("\n".join(out))


def check(binary):
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "check.json"
        subprocess.run([binary, f"--benchmark_filter={ALLOCATION_FREE}",
                        "--benchmark_min_time=0.001", f"--benchmark_out={out}",
                        "--benchmark_out_format=json"], check=True, stdout=subprocess.DEVNULL)
        data = json.loads(out.read_text())
    if data["context"].get("allocations_counted") != "yes":
        print("allocations are not counted in this build (sanitizers): only errors checked")
    failures = []
    checked = 0
    for entry in data["benchmarks"]:
        checked += 1
        if entry.get("error_occurred"):
            failures.append(f"{entry['name']}: error: {entry.get('error_message', '')}")
        elif entry.get("allocs_per_eval", 0.0) > 0.0:
            failures.append(f"{entry['name']}: {entry['allocs_per_eval']:g} allocations per "
                            "evaluation")
    if checked == 0:
        failures.append(f"no benchmark matches {ALLOCATION_FREE}")
    for failure in failures:
        print(failure)
    print(f"{checked} contact-kernel benchmarks checked, {len(failures)} failing")
    return 1 if failures else 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--check":
        return check(argv[2])
    if len(argv) == 3:
        summarize(argv[1], argv[2])
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
