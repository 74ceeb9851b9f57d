"""The generated waving sheet of `animgc_bench large` as a user would hand it
to the command line: a .pvd of binary .vtp frames (float32 points, 32-bit
ids, VTK's default zlib, or LZMA as ../shared/data's series), and the same
points as a speed_peers.py dump.

    build/bin/animgc-pvpython --no-mpi bench/make_sheet_pvd.py POINTS FRAMES OUT_DIR [lzma]

Writes OUT_DIR/sheet.pvd, OUT_DIR/sheet_NNNN.vtp and OUT_DIR/sheet.f32.
The formula is animgc_bench's (bench/animgc_bench.cpp, Large): the same
sequence for the Core's encode and the CLI's.
"""
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def sheet_points(v, side, t):
    """The float32 points of the sheet's vertices v (indices into side x side) at time t."""
    x = (v % side).astype(np.float64) / side
    y = (v // side).astype(np.float64) / side
    points = np.empty((len(v), 3), dtype=np.float32)
    points[:, 0] = x + 0.02 * np.sin(6 * y + t)
    points[:, 1] = y
    points[:, 2] = 0.1 * np.sin(8 * x - 3 * t) * np.cos(5 * y + t) + 0.05 * x * y * np.sin(2 * t)
    return points


def sheet_triangles(side, rows):
    """The triangles of the first `rows` rows of squares, numbered from the first row's first point."""
    i, j = np.meshgrid(np.arange(side - 1), np.arange(rows))
    a = (j * side + i).ravel()
    b, c = a + 1, a + side
    d = c + 1
    return np.stack([np.stack([a, b, d], 1), np.stack([a, d, c], 1)], 1).reshape(-1, 3)


def main():
    target, frames, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    lzma = len(sys.argv) > 4 and sys.argv[4] == "lzma"
    side = int(np.sqrt(float(target)))
    os.makedirs(out, exist_ok=True)
    v = np.arange(side * side)
    triangles = sheet_triangles(side, side - 1)
    polys = vtkCellArray()
    polys.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64), deep=1),
                  numpy_to_vtkIdTypeArray(triangles.ravel().astype(np.int64), deep=1))
    entries = []
    with open(os.path.join(out, "sheet.f32"), "wb") as dump:
        np.array([side * side, frames], dtype=np.uint64).tofile(dump)
        for f in range(frames):
            points = sheet_points(v, side, 0.05 * f)
            points.tofile(dump)
            mesh = vtkPolyData()
            p = vtkPoints()
            p.SetData(numpy_to_vtk(points, deep=1))
            mesh.SetPoints(p)
            mesh.SetPolys(polys)
            writer = vtkXMLPolyDataWriter()
            writer.SetInputData(mesh)
            writer.SetDataModeToBinary()  # appended data trips Debian's expat (../shared/platform.md)
            writer.SetIdTypeToInt32()
            if lzma:
                writer.SetCompressorTypeToLZMA()
            name = "sheet_%04d.vtp" % f
            writer.SetFileName(os.path.join(out, name))
            writer.Write()
            entries.append('    <DataSet timestep="%d" file="%s"/>' % (f, name))
    with open(os.path.join(out, "sheet.pvd"), "w") as pvd:
        pvd.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n' +
                  "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    print(side * side, frames)


if __name__ == "__main__":
    main()
