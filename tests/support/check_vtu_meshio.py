"""Opens VTU files with meshio (an independent reader, Debian's python3-meshio) and
prints, as JSON, what the ParaView-output test compares with its own decoding:
per file the point count, the cells per VTK type, and for every point and cell
array its shape and its sum of absolute values.

Usage: check_vtu_meshio.py OUT.json FILE.vtu...   (exit 1 if a file cannot be read)"""
import json
import sys

import meshio
import numpy


def describe(path):
    mesh = meshio.read(path)
    cells = {}
    for block in mesh.cells:
        cells[block.type] = cells.get(block.type, 0) + len(block.data)
    point_data = {name: {"shape": list(values.shape),
                         "abs_sum": float(numpy.abs(values).sum())}
                  for name, values in mesh.point_data.items()}
    cell_data = {}
    for name, blocks in mesh.cell_data.items():
        values = numpy.concatenate([numpy.asarray(b).reshape(len(b), -1) for b in blocks])
        cell_data[name] = {"count": int(values.shape[0]),
                           "abs_sum": float(numpy.abs(values).sum())}
    return {"points": int(mesh.points.shape[0]),
            "points_abs_sum": float(numpy.abs(mesh.points).sum()),
            "cells": cells, "point_data": point_data, "cell_data": cell_data}


def main(out, paths):
    try:
        described = {path: describe(path) for path in paths}
        with open(out, "w", encoding="utf-8") as handle:
            json.dump(described, handle)
    except Exception as error:  # the test reports any reader failure as such
        print(f"check_vtu_meshio: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:]))
