#!/usr/bin/env python3
"""Writes the N x N plain-weave scale scenes weave_N.toml (docs/scenes.md §5).

Each scene is paper case 5 (paper/fibres_twisting.toml) grown from 3 weft x 5
warp to N weft x N warp fibres: the fibre spacings, sections, material, mesh
density, crossing gap, penalty and the three steps (wave the warps apart,
release them into contact, twist the middle weft end C by 2 pi) are those of
the paper patch, only the patch is larger. docs/scenes.md §5 gives the choices
and why the release is a ramped unloading here rather than one free sub-step.

    benchmarks/scenes/scale/make_weave.py            # N = 4, 8, 16, 32, 64
    benchmarks/scenes/scale/make_weave.py 4 8        # only these
    benchmarks/scenes/scale/make_weave.py --stdout 6 # print one scene

python3 standard library only. The files are written beside this script.
"""
import math
import os
import sys

DEFAULT_SIZES = [4, 8, 16, 32, 64]

# Paper case 5 (docs/scenes.md §1, "Case 5").
WEFT_SPACING = 1.0 / 3.0  # m, wefts along x at y = (i + 1/2) * WEFT_SPACING
WARP_SPACING = 0.2  # m, warps along y at x = (j + 1/2) * WARP_SPACING
WEFT_SECTION = (0.03, 0.01)  # a, b (b vertical), n = 2
WARP_SECTION = (0.02, 0.005)
ELEMENTS_PER_WEFT_SPAN = 3  # 15 elements over the 5 warp spacings of the paper weft
ELEMENTS_PER_WARP_SPAN = 5  # 15 elements over the 3 weft spacings of the paper warp
AMPLITUDE = 0.03  # m, wave of the warps at the crossings
WAVELENGTH = 2.0 * WEFT_SPACING  # one over/under per weft spacing
E, NU = 1.0e9, 0.3
PENALTY = 2.59e5  # N/m, Hertz rule of docs/scenes.md §1 (depends on E, nu, R only)

# Sub-steps of the scale scenes (choice, docs/scenes.md §5).
LAY_SUBSTEPS = 10
TWIST_SUBSTEPS = 25  # 14.4 deg each (the paper patch: 100); adaptive
MAX_BISECTIONS = 8  # a failed sub-step is halved at most 8 times (1/256 of it)
TWIST_DEG = 360.0


def holding_tension() -> float:
    """Horizontal tension H [N] of a warp waved by w = A sin(k y) between fixed ends.

    The wave lengthens the warp by the mean of sqrt(1 + w'^2) - 1 (about (kA)^2/4,
    2 %); its axial force N = H sqrt(1 + w'^2) stretches it by N / EA, so
    H = EA (mean sqrt(1 + w'^2) - 1) / mean(1 + w'^2) (midpoint rule over one period).
    """
    k = 2.0 * math.pi / WAVELENGTH
    a, b = WARP_SECTION
    area = math.pi * a * b
    points = 4000
    slopes = [k * AMPLITUDE * math.cos(2.0 * math.pi * (i + 0.5) / points) for i in range(points)]
    stretch = sum(math.sqrt(1.0 + s * s) for s in slopes) / points - 1.0
    metric = sum(1.0 + s * s for s in slopes) / points
    return E * area * stretch / metric


def holding_forces(length: float, elements: int, phase: float) -> list[float]:
    """Vertical nodal forces that hold a warp of `elements` three-node elements in its wave.

    The load per length that keeps w = A sin(k y + phase) in equilibrium is
    q = (H k^2 + EI k^4) w (tension and bending, H from holding_tension); the nodal
    forces are its consistent loads (5-point Gauss per element). Node 2 e + m is node
    m of element e. The end nodes (supported) get none.
    """
    k = 2.0 * math.pi / WAVELENGTH
    a, b = WARP_SECTION
    inertia = math.pi * a * b**3 / 4.0  # ellipse, bending in z (b vertical)
    q_amplitude = (holding_tension() * k * k + E * inertia * k**4) * AMPLITUDE
    gauss = [
        (0.0, 128.0 / 225.0),
        (-math.sqrt(5.0 - 2.0 * math.sqrt(10.0 / 7.0)) / 3.0, (322.0 + 13.0 * math.sqrt(70.0)) / 900.0),
        (math.sqrt(5.0 - 2.0 * math.sqrt(10.0 / 7.0)) / 3.0, (322.0 + 13.0 * math.sqrt(70.0)) / 900.0),
        (-math.sqrt(5.0 + 2.0 * math.sqrt(10.0 / 7.0)) / 3.0, (322.0 - 13.0 * math.sqrt(70.0)) / 900.0),
        (math.sqrt(5.0 + 2.0 * math.sqrt(10.0 / 7.0)) / 3.0, (322.0 - 13.0 * math.sqrt(70.0)) / 900.0),
    ]
    h = length / elements
    forces = [0.0] * (2 * elements + 1)
    for e in range(elements):
        y0 = e * h
        for xi, weight in gauss:
            y = y0 + 0.5 * h * (xi + 1.0)
            q = q_amplitude * math.sin(k * y + phase)
            shape = (0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0))
            for m in range(3):
                forces[2 * e + m] += weight * 0.5 * h * shape[m] * q
    forces[0] = forces[-1] = 0.0
    return forces


def crossing_nodes(n: int, elements_per_span: int) -> list[int]:
    """Node numbers of a fibre at its N crossings, half a spacing in from its ends.

    A fibre with `elements_per_span` three-node elements per spacing of the fibres it
    crosses has 2 elements_per_span node intervals per spacing; the crossing is the
    node in the middle (an odd count of elements per span puts it at a middle node).
    """
    per_span = 2 * elements_per_span
    return [per_span * i + per_span // 2 for i in range(n)]


def beam_block(name, start, end, elements, section):
    """One [[beam]] table of a straight quadratic fibre, b axis vertical."""
    return [
        "[[beam]]",
        f'name = "{name}"',
        f"start = {start}",
        f"end = {end}",
        f"elements = {elements}",
        'element_type = "quadratic"',
        f'section = "{section}"',
        'material = "fibre"',
        "b_axis = [0.0, 0.0, 1.0]",
        "",
    ]


def fmt(value: float) -> str:
    text = repr(round(float(value), 12))
    return text


def weave(n: int) -> str:
    weft_length = n * WARP_SPACING
    warp_length = n * WEFT_SPACING
    weft_y = [(i + 0.5) * WEFT_SPACING for i in range(n)]
    warp_x = [(j + 0.5) * WARP_SPACING for j in range(n)]
    twisted = n // 2  # the middle weft (weft1 of the paper patch for n = 3)
    weft_elements = ELEMENTS_PER_WEFT_SPAN * n
    warp_elements = ELEMENTS_PER_WARP_SPAN * n
    elements = n * (weft_elements + warp_elements)
    command = f"benchmarks/scenes/scale/make_weave.py {n}"
    out = [
        f"# Generated by {command} (do not edit: rerun the generator).",
        f"# Plain weave of {n} weft x {n} warp fibres: paper case 5 (paper/fibres_twisting.toml)",
        "# grown to a larger patch with the same fibre data; choices in docs/scenes.md §5.",
        f"#   wefts along x, x from 0 to {fmt(weft_length)}, at y = (i + 1/2)/3 (spacing 1/3 m as",
        f"#     in the paper), {weft_elements} three-node elements each; section a = 0.03, b = 0.01;",
        f"#   warps along y, y from 0 to {fmt(warp_length)}, at x = 0.2 (j + 1/2) (spacing 0.2 m),",
        f"#     {warp_elements} three-node elements each; section a = 0.02, b = 0.005; b vertical;",
        "#   E = 1e9, nu = 0.3; supports as in the paper (weft ends clamped, warp ends hold",
        "#     ux, uy, uz, ry, rz); at every crossing the warp's ux and the weft's uy are",
        "#     held (a stand-in for the friction the frictionless contact lacks: without",
        "#     it the fibres slide sideways along each other, docs/scenes.md §5); penalty",
        "#     2.59e5 N/m by the same Hertz rule.",
        f"#   {n * n} crossings, {elements} elements, {n * (2 * weft_elements + 2 * warp_elements + 2)}"
        " nodes.",
        "# Steps:",
        "#   open_gaps (0-1, 1 sub-step): warp j gets w = A sin(2 pi y / lambda + j pi),",
        "#     A = 0.03, lambda = 2/3, as in the paper: gap 0.015 at every crossing, the weft",
        "#     above the warp where w < 0 and below where w > 0 (plain weave); wefts unloaded.",
        "#   release (1-2, 1 sub-step): the waves are no longer prescribed, as in the paper, but",
        "#     each interior warp node now carries a vertical holding force: the consistent",
        f"#     nodal load of q = (H k^2 + EI k^4) w, H = {holding_tension():.1f} N the tension of the",
        "#     waved warp (make_weave.py holding_forces), so the warps stay near their wave.",
        f"#   lay_down (2-3, {LAY_SUBSTEPS} sub-steps, adaptive): the holding forces are taken off",
        "#     linearly (the step adds their negatives): the warps come down onto the wefts",
        "#     gradually and every crossing closes. (The paper patch releases in one free",
        "#     sub-step; from N = 8 on that diverges, docs/scenes.md §5.)",
        f"#   twist_C (3-4, {TWIST_SUBSTEPS} sub-steps, adaptive): C = weft{twisted}.end rotated by",
        f"#     {fmt(TWIST_DEG)} deg about global x, as in the paper (which takes 100 sub-steps; 25",
        "#     give the same reaction at C within 1e-4 on N = 8, at 2/5 of the Newton iterations).",
        f"#   A failed sub-step is bisected at most {MAX_BISECTIONS} times (the paper scenes: 10).",
        "[scene]",
        f'name = "weave_{n}"',
        f'description = "Plain weave of {n} x {n} fibres (paper case 5 data): waved apart, '
        f'released and laid down into contact over {LAY_SUBSTEPS} sub-steps, middle weft twisted '
        'by 2 pi"',
        "",
        "[[material]]",
        'name = "fibre"',
        f"E = {E:.1e}",
        f"nu = {NU}",
        "",
        "[[section]]",
        'name = "weft"',
        f"a = {WEFT_SECTION[0]}",
        f"b = {WEFT_SECTION[1]}",
        "n = 2",
        "",
        "[[section]]",
        'name = "warp"',
        f"a = {WARP_SECTION[0]}",
        f"b = {WARP_SECTION[1]}",
        "n = 2",
        "",
    ]
    for i, y in enumerate(weft_y):
        out += beam_block(f"weft{i}", f"[0.0, {fmt(y)}, 0.0]",
                          f"[{fmt(weft_length)}, {fmt(y)}, 0.0]", weft_elements, "weft")
    for j, x in enumerate(warp_x):
        out += beam_block(f"warp{j}", f"[{fmt(x)}, 0.0, 0.0]",
                          f"[{fmt(x)}, {fmt(warp_length)}, 0.0]", warp_elements, "warp")
    for i in range(n):
        for end in ("start", "end"):
            driven = "true" if (i == twisted and end == "end") else "false"
            out += ["[[support]]", f'node = "weft{i}.{end}"', 'dofs = "all"', f"driven = {driven}", ""]
    for j in range(n):
        for end in ("start", "end"):
            out += [
                "[[support]]",
                f'node = "warp{j}.{end}"',
                'dofs = ["ux", "uy", "uz", "ry", "rz"]',
                "driven = true",
                "",
            ]
    for j in range(n):
        for node in crossing_nodes(n, ELEMENTS_PER_WARP_SPAN):
            out += ["[[support]]", f'node = "warp{j}.{node}"', 'dofs = ["ux"]', ""]
    for i in range(n):
        for node in crossing_nodes(n, ELEMENTS_PER_WEFT_SPAN):
            out += ["[[support]]", f'node = "weft{i}.{node}"', 'dofs = ["uy"]', ""]
    out += ["[[monitor]]", 'name = "C"', f'node = "weft{twisted}.end"', ""]
    out += ["[[step]]", 'name = "open_gaps"', "end_time = 1.0", "substeps = 1", ""]
    for j in range(n):
        out += [
            "  [[step.wave]]",
            f'  beam = "warp{j}"',
            '  component = "uz"',
            f"  amplitude = {AMPLITUDE}",
            f"  wavelength = {fmt(WAVELENGTH)}",
            '  along = "y"',
            f"  phase = {fmt(j * math.pi)}",
            "",
        ]
    holding = [holding_forces(warp_length, warp_elements, j * math.pi) for j in range(n)]
    for name, end_time, substeps, sign in (("release", 2.0, 1, 1.0),
                                           ("lay_down", 3.0, LAY_SUBSTEPS, -1.0)):
        out += ["[[step]]", f'name = "{name}"', f"end_time = {end_time}", f"substeps = {substeps}",
                f"max_bisections = {MAX_BISECTIONS}"]
        out.append("load = [")
        for j in range(n):
            for node, force in enumerate(holding[j]):
                if 0 < node < len(holding[j]) - 1:
                    out.append(f'  {{ node = "warp{j}.{node}", force = [0.0, 0.0, {sign * force:.6e}] }},')
        out += ["]", ""]
    out += [
        "[[step]]",
        'name = "twist_C"',
        "end_time = 4.0",
        f"substeps = {TWIST_SUBSTEPS}",
        "adaptive = true",
        f"max_bisections = {MAX_BISECTIONS}",
        "",
        "  [[step.motion]]",
        f'  node = "weft{twisted}.end"',
        "  rotation_axis = [1.0, 0.0, 0.0]",
        f"  rotation_angle_deg = {fmt(TWIST_DEG)}",
        "",
        "[contact]",
        'formulation = "msms"',
        f"penalty = {PENALTY:.2e}",
        'penalty_rule = "Hertz, two spheres of radius R = smaller semi-axis of the two fibres '
        "(0.005), E = 1e9, nu = 0.3; secant stiffness F/delta at delta = R/100 "
        '(as paper/fibres_twisting.toml): 2.590e5 N/m"',
        "",
        "[output]",
        "vtk = false",
        "",
    ]
    return "\n".join(out)


def main(argv: list[str]) -> None:
    to_stdout = "--stdout" in argv
    args = [a for a in argv if a != "--stdout"]
    if any(not a.isdigit() or int(a) < 2 for a in args):
        sys.exit(f"usage: {sys.argv[0]} [--stdout] [N ...]   (N >= 2; default {DEFAULT_SIZES})")
    sizes = [int(a) for a in args] or DEFAULT_SIZES
    here = os.path.dirname(os.path.abspath(__file__))
    for n in sizes:
        text = weave(n)
        if to_stdout:
            sys.stdout.write(text)
            continue
        with open(os.path.join(here, f"weave_{n}.toml"), "w", encoding="utf-8") as f:
            f.write(text)


if __name__ == "__main__":
    main(sys.argv[1:])
