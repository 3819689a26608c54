#!/usr/bin/env python3
"""Check gearsph's ParaView output with the VTK library's own XML reader.

Usage:
    python3 scripts/check_vtk.py FILE.vtu|FILE.pvd [--points N] [--arrays a,b,c]

For a .vtu the file is read with vtkXMLUnstructuredGridReader; for a .pvd the collection is parsed and every
referenced .vtu (relative to the .pvd's directory) is read. Prints, per data file, the point count and the
point-data arrays (name and component count). Exits with 1 when a file cannot be read, when the reader reports
an error, when an array's tuple count differs from the point count, when --points is given and a file has a
different number of points, or when --arrays names an array that a file lacks; with 2 for bad arguments.
"""

import argparse
import os
import sys
import xml.etree.ElementTree as ET

try:
    import vtk
except ImportError:
    print("check_vtk: the Python package `vtk` is needed (pip install vtk)", file=sys.stderr)
    sys.exit(2)


def observe(obj, messages):
    """Appends the text of every error and warning event of `obj` to `messages`."""

    @vtk.calldata_type(vtk.VTK_STRING)
    def on_event(caller, event, call_data=None):
        messages.append(f"{event}: {call_data}" if call_data else event)

    obj.AddObserver(vtk.vtkCommand.ErrorEvent, on_event)
    obj.AddObserver(vtk.vtkCommand.WarningEvent, on_event)


def read_vtu(path):
    """Reads one .vtu; returns (grid, list of problems)."""
    problems = []
    if not os.path.isfile(path):
        return None, [f"{path}: no such file"]
    reader = vtk.vtkXMLUnstructuredGridReader()
    messages = []
    observe(reader, messages)
    reader.SetFileName(path)
    reader.Update()
    problems.extend(f"{path}: reader {m}" for m in messages)
    grid = reader.GetOutput()
    if grid is None:
        problems.append(f"{path}: the reader produced no grid")
    return grid, problems


def check_grid(path, grid, points, arrays):
    """Prints a summary of `grid` and returns the list of failed checks."""
    problems = []
    n = grid.GetNumberOfPoints()
    point_data = grid.GetPointData()
    names = []
    for i in range(point_data.GetNumberOfArrays()):
        array = point_data.GetArray(i)
        if array is None:
            continue
        names.append(array.GetName())
        print(f"    {array.GetName()}: {array.GetNumberOfComponents()} components, {array.GetDataTypeAsString()}")
        if array.GetNumberOfTuples() != n:
            problems.append(f"{path}: array {array.GetName()} has {array.GetNumberOfTuples()} tuples, {n} points")
    print(f"{path}: {n} points, {grid.GetNumberOfCells()} cells, arrays: {', '.join(names)}")
    if points is not None and n != points:
        problems.append(f"{path}: {n} points, {points} expected")
    for name in arrays:
        if name not in names:
            problems.append(f"{path}: array {name} missing (has: {', '.join(names)})")
    return problems


def pvd_entries(path):
    """The (timestep, file path) entries of a .pvd collection, files resolved against its directory."""
    root = ET.parse(path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise ValueError(f"{path}: not a VTKFile of type Collection")
    base = os.path.dirname(os.path.abspath(path))
    entries = []
    for dataset in root.iter("DataSet"):
        file = dataset.get("file")
        if not file:
            raise ValueError(f"{path}: a DataSet without a file attribute")
        entries.append((float(dataset.get("timestep", "0")), os.path.join(base, file)))
    return entries


def main():
    parser = argparse.ArgumentParser(description="Check a gearsph .vtu or .pvd with the VTK reader.")
    parser.add_argument("file", help="a .vtu file or a .pvd collection")
    parser.add_argument("--points", type=int, help="expected number of points in every data file")
    parser.add_argument("--arrays", default="", help="comma-separated point-data arrays every file must have")
    args = parser.parse_args()
    arrays = [a for a in args.arrays.split(",") if a]

    problems = []
    if args.file.endswith(".pvd"):
        try:
            entries = pvd_entries(args.file)
        except (ET.ParseError, ValueError, OSError) as e:
            print(f"check_vtk: {e}", file=sys.stderr)
            return 1
        if not entries:
            problems.append(f"{args.file}: the collection lists no data files")
        print(f"{args.file}: {len(entries)} data files")
        times = [t for t, _ in entries]
        if times != sorted(times):
            problems.append(f"{args.file}: timesteps are not in increasing order")
        files = [f for _, f in entries]
    else:
        files = [args.file]

    for path in files:
        grid, read_problems = read_vtu(path)
        problems.extend(read_problems)
        if grid is not None:
            problems.extend(check_grid(path, grid, args.points, arrays))

    for p in problems:
        print(f"FAILED {p}", file=sys.stderr)
    if problems:
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
