#!/usr/bin/env python3
"""The figures of a suite's results folder (run by `beamcontact bench` and `merge`).

Usage: suite_figures.py OUT

Reads OUT/runs.csv (one row per run, written by the harness) and the per-run records
OUT/records/<run>/ (record.json, steps.csv, contacts.csv, monitors.csv, snapshots/),
and writes into OUT, each PNG under a temporary name first:
  time_vs_error.png       run time against error per formulation, per scene (log-log),
                          the Pareto front (no run both faster and more accurate) marked
  newton_per_substep.png  Newton iterations of every converged sub-step over time
  penetration.png         the deepest penetration of every converged sub-step over time
  cost_per_iteration.png  solve time per Newton iteration against the mean number of
                          active contacts (log-log) with the fitted slope
  scale.png               runs of the N x N weave scenes (scene name weave_N, the scale
                          suite): time per Newton iteration, broad-phase and linear-solve
                          time per iteration, peak memory and wall time against the N^2
                          crossings (log-log), slopes fitted over N = 8..64, against the
                          targets (slope <= 1.1, N = 64 under 60 s)
  picture_<scene>.png     the deformed beams at the snapshot times with the contact
                          points, from the surface points of the VTU tessellation
  monitors_<scene>.png    displacement and reaction force of the monitored nodes
and figures.json, the list of figures with a title and a description, which the
harness puts into OUT/README.md. Figures without data are not made. Messages go to
stderr; nothing is printed on stdout.
"""
import csv
import json
import math
import os
import sys

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

MARKERS = "os^Dv<>pXh*"


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out, name, title, description, figures):
    path = os.path.join(out, name)
    fig.savefig(path + ".tmp.png", dpi=110)
    plt.close(fig)
    os.replace(path + ".tmp.png", path)
    figures.append({"file": name, "title": title, "description": description})
    print(f"wrote {path}", file=sys.stderr)


def label(row):
    text = row["formulation"]
    record = row.get("_record") or {}
    sweep = record.get("sweep") or {}
    for key in record.get("sweep_order") or []:
        text += f", {key} {sweep.get(key, '')}"
    if row.get("role") == "reference":
        text += " (ref.)"
    return text


def by_scene(rows):
    scenes = {}
    for row in rows:
        scenes.setdefault(row["scene_name"], []).append(row)
    return scenes


def plain_log_axes(ax, xs, ys):
    """Log-log axes spanning at least a factor 4 around the data, ticks at 1, 2, 5 × 10^k."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    for values, set_limits, axis in ((xs, ax.set_xlim, ax.xaxis), (ys, ax.set_ylim, ax.yaxis)):
        low, high = min(values), max(values)
        middle = math.sqrt(low * high)
        low, high = min(low / 1.3, middle / 2.0), max(high * 1.3, middle * 2.0)
        set_limits(low, high)
        decades = math.log10(high / low)
        axis.set_minor_locator(matplotlib.ticker.LogLocator(subs="auto"))
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        if decades > 2.5:  # wide: decades only, as powers of ten
            axis.set_major_locator(matplotlib.ticker.LogLocator(numticks=7))
            axis.set_major_formatter(matplotlib.ticker.LogFormatterSciNotation())
        else:
            subs = (1.0, 3.0) if decades > 1.2 else (1.0, 2.0, 5.0)
            axis.set_major_locator(matplotlib.ticker.LogLocator(subs=subs))
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:.3g}"))


def grid(count, width=4.6, height=3.6):
    columns = min(3, count)
    lines = int(math.ceil(count / columns))
    fig, axes = plt.subplots(lines, columns, figsize=(width * columns, height * lines),
                             squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def formulation_styles(rows):
    names = sorted({row["formulation"] for row in rows})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {name: (colours[i % len(colours)], MARKERS[i % len(MARKERS)])
            for i, name in enumerate(names)}


def time_vs_error(out, rows, figures):
    scenes = {}
    for row in rows:
        error, time = number(row.get("error")), number(row.get("wall_time_s"))
        if error is not None and error > 0 and time is not None and time > 0:
            scenes.setdefault(row["scene_name"], []).append((error, time, row))
    if not scenes:
        return
    styles = formulation_styles(rows)
    fig, axes = grid(len(scenes))
    for ax, (scene, points) in zip(axes, sorted(scenes.items())):
        for name, (colour, marker) in styles.items():
            mine = [(e, t) for e, t, r in points if r["formulation"] == name]
            if mine:
                ax.scatter([e for e, _ in mine], [t for _, t in mine], color=colour,
                           marker=marker, label=name, zorder=3)
        front, best = [], math.inf
        for error, time, _ in sorted(points, key=lambda p: (p[0], p[1])):
            if time < best:
                front.append((error, time))
                best = time
        ax.step([e for e, _ in front], [t for _, t in front], where="post", color="black",
                linewidth=0.8, zorder=2, label="Pareto front")
        ax.scatter([e for e, _ in front], [t for _, t in front], facecolors="none",
                   edgecolors="black", s=90, zorder=4)
        plain_log_axes(ax, [e for e, _, _ in points], [t for _, t, _ in points])
        kinds = sorted({r.get("error_kind") or "" for _, _, r in points})
        ax.set_xlabel(f"{kinds[0]} error" if len(kinds) == 1 and kinds[0] else "error")
        ax.set_ylabel("wall time [s]")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out, "time_vs_error.png", "Run time against error",
         "Wall time of each run against its error (the `error` column, of the kind on the axis: "
         "see the table of errors above), one panel per scene, one marker per formulation; the black step "
         "line and circles mark the Pareto front (no other run is both faster and more accurate). "
         "Runs with zero error (a reference against itself) are not shown.", figures)


def series(rows, reader):
    """Per scene: (row, times, values) of every run with data."""
    scenes = {}
    for row in rows:
        data = reader(row)
        if data and data[0]:
            scenes.setdefault(row["scene_name"], []).append((row, data[0], data[1]))
    return scenes


def line_panels(out, scenes, name, title, ylabel, description, figures, log=False):
    if not scenes:
        return
    fig, axes = grid(len(scenes))
    for ax, (scene, lines) in zip(axes, sorted(scenes.items())):
        many = len(lines) > 8
        for row, times, values in lines:
            ax.plot(times, values, linewidth=0.7 if many else 1.2,
                    drawstyle="steps-post" if not log else "default", label=label(row))
        ax.set_title(scene)
        ax.set_xlabel("time")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        if not many:
            ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, out, name, title, description, figures)


def newton_series(row):
    steps = read_csv(os.path.join(row["_folder"], "steps.csv"))
    times = [number(s["time"]) for s in steps]
    values = [number(s["iterations"]) for s in steps]
    pairs = [(t, v) for t, v in zip(times, values) if t is not None and v is not None]
    return [t for t, _ in pairs], [v for _, v in pairs]


def penetration_series(row):
    if not os.path.exists(os.path.join(row["_folder"], "contacts.csv")):
        return None
    deepest = {}
    for contact in read_csv(os.path.join(row["_folder"], "contacts.csv")):
        substep, gap = contact.get("substep"), number(contact.get("gap"))
        if gap is not None:
            deepest[substep] = max(deepest.get(substep, 0.0), -gap)
    times, values = [], []
    for step in read_csv(os.path.join(row["_folder"], "steps.csv")):
        t = number(step["time"])
        if t is not None:
            times.append(t)
            values.append(deepest.get(step["substep"], 0.0))
    return times, values


def cost_per_iteration(out, rows, figures):
    points = []
    for row in rows:
        contacts, cost = number(row.get("active_contacts_mean")), number(
            row.get("time_per_newton_iteration_s"))
        if contacts is not None and contacts > 0 and cost is not None and cost > 0:
            points.append((contacts, cost, row))
    if not points:
        return
    styles = formulation_styles(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for name, (colour, marker) in styles.items():
        mine = [(c, t) for c, t, r in points if r["formulation"] == name]
        if mine:
            ax.scatter([c for c, _ in mine], [1e3 * t for _, t in mine], color=colour,
                       marker=marker, label=name)
    xs = np.log10([c for c, _, _ in points])
    ys = np.log10([1e3 * t for _, t, _ in points])
    slope_text = "too few distinct contact counts to fit a slope"
    if len(set(np.round(xs, 6))) >= 2:
        slope, intercept = np.polyfit(xs, ys, 1)
        grid_x = np.linspace(xs.min(), xs.max(), 20)
        ax.plot(10 ** grid_x, 10 ** (intercept + slope * grid_x), "k--", linewidth=0.8,
                label=f"fit: slope {slope:.2f}")
        slope_text = f"the least-squares line of log(cost) on log(contacts) has slope {slope:.2f}"
    plain_log_axes(ax, [c for c, _, _ in points], [1e3 * t for _, t, _ in points])
    ax.set_xlabel("active contacts, mean over the converged sub-steps")
    ax.set_ylabel("solve time per Newton iteration [ms]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out, "cost_per_iteration.png", "Cost per Newton iteration against active contacts",
         "Solve time divided by the Newton iterations of each run with contact, against its mean "
         f"number of active contacts (log-log); {slope_text}. The cost includes the beams' "
         "assembly and the linear solve, so it grows with the mesh as well.", figures)


SCALE_FIT_FROM = 8  # the scale slopes are fitted over N >= 8 (N = 4 is dominated by overheads)
SCALE_SLOPE_TARGET = 1.1  # time per Newton iteration against N^2
SCALE_TIME_TARGET_S = 60.0  # wall time of N = 64


def weave_size(row):
    name = row.get("scene_name") or ""
    head, _, tail = name.rpartition("_")
    return int(tail) if head == "weave" and tail.isdigit() else None


def fitted_slope(points):
    """Least-squares slope of log y on log x over the points with N >= SCALE_FIT_FROM."""
    chosen = [(x, y) for n, x, y in points if n >= SCALE_FIT_FROM and x > 0 and y and y > 0]
    if len({x for x, _ in chosen}) < 2:
        return None
    slope, _ = np.polyfit(np.log10([x for x, _ in chosen]), np.log10([y for _, y in chosen]), 1)
    return float(slope)


def scale(out, rows, figures):
    """Cost of the N x N weave runs against the N^2 crossings, with fitted slopes."""
    runs = [(weave_size(row), row) for row in rows if row.get("role") != "reference"]
    runs = [(n, row) for n, row in runs if n is not None]
    if len({n for n, _ in runs}) < 2:
        return
    quantities = [
        ("time_per_newton_iteration_s", 1e3, "solve time per Newton iteration [ms]", "per iteration"),
        ("broad_phase_time_s", 1e3, "broad phase per Newton iteration [ms]", "broad phase"),
        ("linear_solve_time_s", 1e3, "linear solve per Newton iteration [ms]", "linear solve"),
        ("peak_rss_mb", 1.0, "peak resident memory [MB]", "peak memory"),
        ("wall_time_s", 1.0, "wall time of the run [s]", "wall time"),
    ]
    per_iteration = {"broad_phase_time_s", "linear_solve_time_s"}
    series = {}
    for n, row in runs:
        series.setdefault(label(row), []).append((n, row))
    fig, axes = grid(len(quantities))
    notes = []
    slopes_per_iteration = []
    for ax, (key, factor, ylabel, short) in zip(axes, quantities):
        xs_all, ys_all = [], []
        texts = []
        for i, (name, members) in enumerate(sorted(series.items())):
            points = []
            for n, row in sorted(members, key=lambda m: m[0]):
                value = number(row.get(key))
                iterations = number(row.get("newton_iterations"))
                if value is None:
                    continue
                if key in per_iteration:
                    if not iterations:
                        continue
                    value /= iterations
                points.append((n, float(n * n), factor * value, row.get("converged") == "1"))
            if not points:
                continue
            colour = plt.rcParams["axes.prop_cycle"].by_key()["color"][i % 10]
            xs = [p[1] for p in points]
            ys = [p[2] for p in points]
            ax.plot(xs, ys, "-", color=colour, linewidth=0.8)
            ax.scatter([p[1] for p in points if p[3]], [p[2] for p in points if p[3]],
                       color=colour, marker=MARKERS[i % len(MARKERS)], label=name)
            failed = [p for p in points if not p[3]]
            if failed:
                ax.scatter([p[1] for p in failed], [p[2] for p in failed], facecolors="none",
                           edgecolors=colour, marker=MARKERS[i % len(MARKERS)],
                           label=f"{name}: not converged")
            slope = fitted_slope([(p[0], p[1], p[2]) for p in points])
            if slope is not None:
                fitted = sorted(p[0] for p in points if p[0] >= SCALE_FIT_FROM)
                texts.append(f"{name} {slope:.2f}")
                if key == "time_per_newton_iteration_s":
                    complete = fitted[-1] >= 64 and all(p[3] for p in points if p[0] >= SCALE_FIT_FROM)
                    slopes_per_iteration.append((name, slope, complete, fitted))
            xs_all += xs
            ys_all += ys
        if not xs_all:
            ax.set_visible(False)
            continue
        if texts:
            notes.append(f"{short}: " + ", ".join(texts))
        plain_log_axes(ax, xs_all, ys_all)
        ax.set_xlabel("crossings N²")
        ax.set_ylabel(ylabel)
        ax.set_title("slope " + ", ".join(t.rpartition(" ")[2] for t in texts) if texts else "",
                     fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        if key == "time_per_newton_iteration_s":
            ax.legend(fontsize=7)
    fig.tight_layout()
    verdicts = []
    for name, slope, complete, fitted in slopes_per_iteration:
        if complete:
            verdicts.append(f"{name}: slope {slope:.2f} "
                            f"({'meets' if slope <= SCALE_SLOPE_TARGET else 'misses'} the target "
                            f"≤ {SCALE_SLOPE_TARGET})")
        else:
            verdicts.append(f"{name}: slope {slope:.2f} over N = "
                            f"{', '.join(str(n) for n in fitted)} only, with runs that did not "
                            f"converge or without N = 64: the target ≤ {SCALE_SLOPE_TARGET} is "
                            "not judged")
    if not any(n == 64 for n, _ in runs):
        verdicts.append(f"no N = 64 run: the target N = 64 < {SCALE_TIME_TARGET_S:.0f} s is not "
                        "judged")
    for name, members in sorted(series.items()):
        largest = max(members, key=lambda m: m[0])
        wall = number(largest[1].get("wall_time_s"))
        if largest[0] == 64 and wall is not None:
            converged = largest[1].get("converged") == "1"
            verdicts.append(f"{name}: N = 64 in {wall:.1f} s "
                            f"({'meets' if converged and wall < SCALE_TIME_TARGET_S else 'misses'} "
                            f"the target < {SCALE_TIME_TARGET_S:.0f} s"
                            f"{'' if converged else ', not converged'})")
    save(fig, out, "scale.png", "Cost against the number of crossings (N × N weave)",
         "Runs of the N × N plain-weave scenes against the N² crossings (log-log; open markers: "
         "runs that did not converge): solve time per Newton iteration, broad-phase and linear-"
         "solve time per Newton iteration (summary timings divided by the Newton iterations), "
         "peak resident memory and wall time. Slopes: least-squares lines of log(value) on "
         f"log(N²) over N = {SCALE_FIT_FROM}..64; " + "; ".join(notes) + ". Targets: "
         + "; ".join(verdicts) + ".", figures)


def read_snapshot(path):
    elements, contacts = {}, []
    for row in read_csv(path):
        point = [number(row["x"]), number(row["y"]), number(row["z"])]
        if None in point:
            continue
        if row["kind"] == "surface":
            key = (row["beam"], int(row["element"]))
            elements.setdefault(key, {})[(int(row["station"]), int(row["around"]))] = point
        elif row["kind"] == "contact":
            contacts.append(point)
    return elements, contacts


def picture(out, row, figures):
    record = row["_record"]
    snapshots = [s for s in record.get("snapshots") or []
                 if os.path.exists(os.path.join(row["_folder"], s["file"]))]
    if not snapshots:
        return
    scene = row["scene_name"]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig = plt.figure(figsize=(4.2 * len(snapshots), 4.4))
    loaded = [read_snapshot(os.path.join(row["_folder"], s["file"])) for s in snapshots]
    everything = np.array([p for elements, contacts in loaded for grid_points in elements.values()
                           for p in grid_points.values()])
    low, high = everything.min(axis=0), everything.max(axis=0)
    centre, half = 0.5 * (low + high), 0.5 * max(high - low) * 1.05
    beams = sorted({beam for elements, _ in loaded for beam, _ in elements})
    for k, (snapshot, (elements, contacts)) in enumerate(zip(snapshots, loaded)):
        # computed_zorder off: the contact points are drawn over the surfaces.
        ax = fig.add_subplot(1, len(snapshots), k + 1, projection="3d", computed_zorder=False)
        for (beam, _), points in elements.items():
            stations = 1 + max(j for j, _ in points)
            around = 1 + max(i for _, i in points)
            quads = []
            for j in range(stations - 1):
                for i in range(around):
                    n = (i + 1) % around
                    corners = [points.get((j, i)), points.get((j, n)), points.get((j + 1, n)),
                               points.get((j + 1, i))]
                    if None not in corners:
                        quads.append(corners)
            colour = colours[beams.index(beam) % len(colours)]
            ax.add_collection3d(Poly3DCollection(quads, facecolor=colour, edgecolor="none",
                                                 alpha=0.8, zorder=1))
        if contacts:
            c = np.array(contacts)
            ax.scatter(c[:, 0], c[:, 1], c[:, 2], color="red", edgecolors="black", s=28,
                       depthshade=False, zorder=10,
                       label=f"{len(contacts)} contact point{'s' if len(contacts) > 1 else ''}")
            ax.legend(fontsize=7, loc="upper left")
        for axis, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
            setter(centre[axis] - half, centre[axis] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_zlabel("z")
        time = snapshot.get("time")
        ax.set_title(f"t = {time:.4g}" if time is not None else "")
    fig.suptitle(f"{scene} ({row['formulation']})")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    times = ", ".join(f"{s['time']:.4g}" for s in snapshots if s.get("time") is not None)
    save(fig, out, f"picture_{scene}.png", f"{scene}: the deformed beams",
         f"The beam surfaces of run `{row['run']}` at t = {times} (the first converged sub-step "
         "at or after each requested time), drawn from the surface points of the VTU "
         "tessellation (snapshots/ of the run), one colour per beam, the contact points in red.",
         figures)


def monitors(out, row, figures):
    table = read_csv(os.path.join(row["_folder"], "monitors.csv"))
    if not table:
        return
    names = sorted({key[:-3] for key in table[0] if key.endswith(".ux")})
    times = [number(r["time"]) for r in table]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for name in names:
        u = [math.sqrt(sum(number(r[f"{name}.u{c}"]) ** 2 for c in "xyz")) for r in table]
        f = [math.sqrt(sum(number(r[f"{name}.f{c}"]) ** 2 for c in "xyz")) for r in table]
        axes[0].plot(times, u, label=name)
        if max(f) > 0:
            axes[1].plot(times, f, label=name)
    axes[0].set_ylabel("|displacement| [m]")
    axes[1].set_ylabel("|reaction force| [N]")
    for ax in axes:
        ax.set_xlabel("time")
        ax.grid(True, alpha=0.3)
        if ax.get_lines():
            ax.legend(fontsize=8)
    scene = row["scene_name"]
    fig.suptitle(f"{scene} ({row['formulation']})")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    save(fig, out, f"monitors_{scene}.png", f"{scene}: monitored nodes",
         f"Magnitude of the total displacement and of the reaction force of every monitored node "
         f"over time, run `{row['run']}` (monitors.csv).", figures)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    rows = read_csv(os.path.join(out, "runs.csv"))
    for row in rows:
        row["_folder"] = os.path.join(out, "records", row["run"])
        try:
            with open(os.path.join(row["_folder"], "record.json")) as f:
                row["_record"] = json.load(f)
        except (OSError, ValueError):
            row["_record"] = {}
    figures = []
    time_vs_error(out, rows, figures)
    line_panels(out, series(rows, newton_series), "newton_per_substep.png",
                "Newton iterations per sub-step", "Newton iterations",
                "Newton iterations of every converged sub-step (steps.csv) over time, one panel "
                "per scene, one line per run (legend when at most 8 runs share a panel).",
                figures)
    line_panels(out, series(rows, penetration_series), "penetration.png",
                "Penetration over time", "max penetration [m]",
                "The deepest penetration −g of the active contacts of every converged sub-step "
                "(contacts.csv; 0 without contact) over time, one panel per scene, one line per "
                "run with contact.", figures)
    cost_per_iteration(out, rows, figures)
    scale(out, rows, figures)
    for row in rows:
        if row["_record"].get("snapshots"):
            picture(out, row, figures)
            monitors(out, row, figures)
    path = os.path.join(out, "figures.json")
    with open(path + ".tmp", "w") as f:
        json.dump({"figures": figures}, f, indent=1)
        f.write("\n")
    os.replace(path + ".tmp", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
