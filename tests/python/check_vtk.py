#!/usr/bin/python3
"""Reads a run directory's ParaView output back with VTK and checks it.

What it checks:
  - every RUN_DIR/vtk/*.pvd parses as a VTK Collection and lists at least one
    data set; every referenced .vtu exists and opens with
    vtkXMLUnstructuredGridReader without errors;
  - every array in every file holds finite values, with as many tuples as the
    points (point data) or cells (cell data);
  - for each --series NAME:ARRAY,ARRAY,...: NAME.pvd exists, at least one of
    its snapshots has points and cells (single snapshots may be empty, e.g. no
    contacts yet), and every snapshot carries each ARRAY as point or cell data
    with the component count given by EXPECTED_COMPONENTS (or ARRAY/N on the
    command line: velocity/3).

How to run it (Debian's python3-vtk9):
  /usr/bin/python3 tests/python/check_vtk.py RUN_DIR \
      --series particles:radius,velocity,kind,id \
      --series contacts:normal_force_N,type,strong --series walls
Exits 0 when everything holds, 1 with one line per failure otherwise, 2 on
bad usage. To check a new series or array, pass it with --series (and add its
component count below when it is not 1).
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

try:
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkObject
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
except ImportError:  # older layouts: the monolithic module
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    vtkObject = vtk.vtkObject
    vtkXMLUnstructuredGridReader = vtk.vtkXMLUnstructuredGridReader

# Component counts of the arrays dfmdem writes (default 1).
EXPECTED_COMPONENTS = {
    # particles
    "velocity": 3,
    "angular_velocity": 3,
    "force": 3,
    # contacts
    "force_N": 3,
    # fluid cells
    "velocity_m_s": 3,
    "darcy_velocity_m_s": 3,
}


def parse_series(text):
    """NAME[:ARRAY[/N],...] -> (NAME, {ARRAY: N})."""
    name, _, rest = text.partition(":")
    arrays = {}
    for item in filter(None, rest.split(",")):
        a, _, n = item.partition("/")
        arrays[a] = int(n) if n else EXPECTED_COMPONENTS.get(a, 1)
    return name, arrays


def pvd_files(pvd_path):
    """The data set files of a .pvd, relative to its folder, in order."""
    root = ET.parse(pvd_path).getroot()
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        raise ValueError("not a VTK Collection file")
    coll = root.find("Collection")
    if coll is None:
        raise ValueError("no <Collection> element")
    out = []
    for ds in coll.findall("DataSet"):
        f = ds.get("file")
        t = ds.get("timestep")
        if not f:
            raise ValueError("a <DataSet> without a file attribute")
        if t is None or not math.isfinite(float(t)):
            raise ValueError(f"{f}: missing or non-finite timestep {t!r}")
        out.append(f)
    if not out:
        raise ValueError("the collection lists no data sets")
    return out


class ErrorCatcher:
    """Collects the messages of VTK ErrorEvents (VTK reports a broken file
    through them, not always through the reader's error code)."""

    def __init__(self):
        self.messages = []

    def __call__(self, obj, event, data=None):
        self.messages.append(str(data) if data is not None else event)


def read_vtu(path):
    """Returns (points, cells, {array: (where, components, tuples, finite)})."""
    # Well-formed XML with the declared sizes first: VTK's reader may return an
    # empty grid for a truncated file without failing.
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    if piece is None:
        raise ValueError("no <UnstructuredGrid><Piece>")
    declared = int(piece.get("NumberOfPoints", -1)), int(piece.get("NumberOfCells", -1))
    reader = vtkXMLUnstructuredGridReader()
    catcher = ErrorCatcher()
    reader.AddObserver("ErrorEvent", catcher)
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0 or catcher.messages:
        raise ValueError(f"VTK reader failed (code {reader.GetErrorCode()}): {' '.join(catcher.messages)[:300]}")
    grid = reader.GetOutput()
    if (grid.GetNumberOfPoints(), grid.GetNumberOfCells()) != declared:
        raise ValueError(f"read {grid.GetNumberOfPoints()} points / {grid.GetNumberOfCells()} cells, "
                         f"the file declares {declared[0]} / {declared[1]}")
    info = {}
    for where, data in (("point", grid.GetPointData()), ("cell", grid.GetCellData())):
        for k in range(data.GetNumberOfArrays()):
            a = data.GetArray(k)
            if a is None:
                continue
            nc, nt = a.GetNumberOfComponents(), a.GetNumberOfTuples()
            finite = bool(np.all(np.isfinite(vtk_to_numpy(a)))) if nt > 0 else True
            info[a.GetName()] = (where, nc, nt, finite)
    pts = grid.GetPoints()
    if pts is not None and pts.GetNumberOfPoints() > 0:
        if not np.all(np.isfinite(vtk_to_numpy(pts.GetData()))):
            raise ValueError("non-finite point coordinates")
    return grid.GetNumberOfPoints(), grid.GetNumberOfCells(), info


def check_run(run_dir, series):
    errors, notes = [], []
    vtk_dir = os.path.join(run_dir, "vtk")
    if not os.path.isdir(vtk_dir):
        return [f"{vtk_dir}: no vtk folder"], notes
    pvds = sorted(f for f in os.listdir(vtk_dir) if f.endswith(".pvd"))
    if not pvds:
        errors.append(f"{vtk_dir}: no .pvd series")
    for name in series:
        if name + ".pvd" not in pvds:
            errors.append(f"{vtk_dir}: series {name}.pvd is missing")
    for pvd in pvds:
        name = pvd[:-4]
        try:
            files = pvd_files(os.path.join(vtk_dir, pvd))
        except (ET.ParseError, ValueError) as e:
            errors.append(f"{pvd}: {e}")
            continue
        expected = series.get(name, {})
        nonempty = 0
        for f in files:
            path = os.path.join(vtk_dir, f)
            where = f"{pvd} -> {f}"
            if not os.path.isfile(path):
                errors.append(f"{where}: file missing")
                continue
            try:
                npts, ncells, info = read_vtu(path)
            except (ET.ParseError, ValueError) as e:
                errors.append(f"{where}: {e}")
                continue
            nonempty += npts > 0 and ncells > 0
            for a, (loc, nc, nt, finite) in info.items():
                want = npts if loc == "point" else ncells
                if nt != want:
                    errors.append(f"{where}: {loc} array {a} has {nt} tuples, expected {want}")
                if not finite:
                    errors.append(f"{where}: {loc} array {a} has non-finite values")
            for a, nc in expected.items():
                if a not in info:
                    errors.append(f"{where}: array {a} missing (has {', '.join(sorted(info)) or 'none'})")
                elif info[a][1] != nc:
                    errors.append(f"{where}: array {a} has {info[a][1]} components, expected {nc}")
        if nonempty == 0:
            errors.append(f"{pvd}: none of its {len(files)} snapshots has points and cells")
        notes.append(f"{pvd}: {len(files)} snapshots ({nonempty} non-empty), arrays checked: "
                     f"{', '.join(expected) or 'all present'}")
    return errors, notes


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--series", action="append", default=[],
                    help="NAME[:ARRAY[/COMPONENTS],...]: a series that must exist, with these arrays")
    args = ap.parse_args(argv)
    vtkObject.GlobalWarningDisplayOff()  # reader problems are reported through error codes
    series = dict(parse_series(s) for s in args.series)
    errors, notes = check_run(args.run_dir, series)
    for n in notes:
        print(n)
    for e in errors:
        print("ERROR:", e, file=sys.stderr)
    if errors:
        print(f"check_vtk: {len(errors)} problem(s) in {args.run_dir}", file=sys.stderr)
        return 1
    print(f"check_vtk: {args.run_dir} OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
