"""Run by ParaView's pvpython, not by pytest: open an XDMF file with ParaView's readers and
dump what each one gives, for every time step and every leaf block.

    pvpython --no-mpi paraview_read.py FILE.xdmf OUT_DIR

OUT_DIR/readers.json: {reader: {"proxy": XML name, "times": [...], "steps": [[{"name",
"points", "cells", "point_cells" (every cell is a vertex or a one-point poly-vertex,
cell k holding point k),
"arrays": {name: [tuples, components]}}, ...], ...]}}; OUT_DIR/READER.npz: the points and
the point arrays, as "STEP/BLOCK/points" and "STEP/BLOCK/ARRAY".
"""

import json
import sys
from pathlib import Path

import numpy as np
from paraview import simple
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import VTK_POLY_VERTEX, VTK_VERTEX

READERS = {
    "OpenDataFile": lambda path: simple.OpenDataFile(path),
    "Xdmf3ReaderT": lambda path: simple.Xdmf3ReaderT(FileName=path),
    "XDMFReader": lambda path: simple.XDMFReader(FileNames=[path]),
}


def leaves(data):
    """(name or None, data set) of the leaves of a composite data set, in order."""
    if not data.IsA("vtkCompositeDataSet"):
        return [(None, data)]
    it = data.NewIterator()
    it.SkipEmptyNodesOn()
    it.InitTraversal()
    out = []
    while not it.IsDoneWithTraversal():
        name = None
        if it.HasCurrentMetaData() and it.GetCurrentMetaData().Has(data.NAME()):
            name = it.GetCurrentMetaData().Get(data.NAME())
        out.append((name, it.GetCurrentDataObject()))
        it.GoToNextItem()
    return out


def point_cells(grid):
    n = grid.GetNumberOfCells()
    if n == 0:
        return False
    types = vtk_to_numpy(grid.GetCellTypesArray())
    cells = grid.GetCells()
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    return bool(np.isin(types, (VTK_VERTEX, VTK_POLY_VERTEX)).all()
                and np.array_equal(conn, np.arange(n)) and np.array_equal(offsets, np.arange(n + 1)))


def main(path, out_dir):
    out_dir = Path(out_dir)
    report = {}
    for label, make in READERS.items():
        proxy = make(path)
        proxy.UpdatePipelineInformation()
        times = proxy.TimestepValues
        times = [times] if isinstance(times, float) else list(times or [])
        alg = proxy.GetClientSideObject()
        arrays, steps = {}, []
        for k, t in enumerate(times):
            alg.UpdateTimeStep(t)
            blocks = []
            for b, (name, grid) in enumerate(leaves(alg.GetOutputDataObject(0))):
                pd = grid.GetPointData()
                info = {"name": name, "points": grid.GetNumberOfPoints(),
                        "cells": grid.GetNumberOfCells(), "point_cells": point_cells(grid),
                        "arrays": {}}
                # copies: the readers release their buffers at the next time step
                if grid.GetPoints() is not None:
                    arrays[f"{k}/{b}/points"] = vtk_to_numpy(grid.GetPoints().GetData()).copy()
                for i in range(pd.GetNumberOfArrays()):
                    arr = pd.GetArray(i)
                    info["arrays"][arr.GetName()] = [arr.GetNumberOfTuples(),
                                                     arr.GetNumberOfComponents()]
                    arrays[f"{k}/{b}/{arr.GetName()}"] = vtk_to_numpy(arr).copy()
                blocks.append(info)
            steps.append(blocks)
        report[label] = {"proxy": proxy.GetXMLName(), "times": times, "steps": steps}
        np.savez(out_dir / f"{label}.npz", **arrays)
        simple.Delete(proxy)
    (out_dir / "readers.json").write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
