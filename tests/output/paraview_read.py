"""Opens XDMF files with ParaView's own readers and writes what they read as JSON; run by
tests/output/test_paraview.py as

    pvbatch --force-offscreen-rendering tests/output/paraview_read.py OUT.json FILE.xdmf...

For each file, each reader (XDMFReader, Xdmf3ReaderT) and each time step: the time, the number of
points and cells, the points per cell, the sum of the point coordinates and, per point-data
array, its tuples, components and sum. A reader that fails is recorded with its error."""
import json
import sys

from paraview import simple
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet


def leaves(data):
    """The datasets of a (possibly composite) VTK data object."""
    if not isinstance(data, vtkCompositeDataSet):
        return [data]
    it = data.NewIterator()
    it.InitTraversal()
    out = []
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def describe(data) -> dict:
    sets = leaves(data)
    points = sum(d.GetNumberOfPoints() for d in sets)
    cells = sum(d.GetNumberOfCells() for d in sets)
    sizes = sorted({d.GetCell(k).GetNumberOfPoints() for d in sets for k in range(d.GetNumberOfCells())})
    xyz = sum(float(dsa.WrapDataObject(d).Points.sum()) for d in sets if d.GetNumberOfPoints())
    arrays = {}
    for d in sets:
        pd = d.GetPointData()
        for k in range(pd.GetNumberOfArrays()):
            a = pd.GetArray(k)
            values = dsa.vtkDataArrayToVTKArray(a)
            arrays[a.GetName()] = [a.GetNumberOfTuples(), a.GetNumberOfComponents(), float(values.sum())]
    return {"points": points, "cells": cells, "points_per_cell": sizes, "coordinate_sum": xyz,
            "arrays": arrays}


def read(reader_name: str, path: str) -> dict:
    try:
        if reader_name == "XDMFReader":
            reader = simple.XDMFReader(FileNames=[path])
        else:
            reader = simple.Xdmf3ReaderT(FileName=[path])
        times = reader.TimestepValues
        times = list(times) if hasattr(times, "__len__") else [times]
        steps = []
        for t in times:
            reader.UpdatePipeline(t)
            steps.append({"time": t, **describe(reader.GetClientSideObject().GetOutputDataObject(0))})
        simple.Delete(reader)
        return {"steps": steps}
    except Exception as error:  # recorded: the test reports it
        return {"error": f"{type(error).__name__}: {error}"}


def main() -> None:
    out, files = sys.argv[1], sys.argv[2:]
    result = {f: {r: read(r, f) for r in ("XDMFReader", "Xdmf3ReaderT")} for f in files}
    with open(out, "w") as stream:
        json.dump(result, stream, indent=1)


main()
