"""Time series as ParaView .pvd collections: whole datasets per step, or
each step split into pieces (a .pvtp of .vtp files with the global point
and cell ids a parallel run needs), and a generated waving sheet."""
import os

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter


def write_pvd(path, entries):
    """A .pvd listing (time, file) entries, times written exactly (repr)."""
    with open(path, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n')
        out.write("\n".join('    <DataSet timestep="%r" part="0" file="%s"/>' % (t, f) for t, f in entries))
        out.write("\n  </Collection>\n</VTKFile>\n")
    return path


def write_dataset(path, data, mode="binary"):
    """data (vtkPolyData or vtkUnstructuredGrid) as .vtp or .vtu; mode
    "binary" (inline, which Debian's expat reads) or "appended"."""
    writer = vtkXMLUnstructuredGridWriter() if isinstance(data, vtkUnstructuredGrid) else vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(data)
    if mode == "appended":
        writer.SetDataModeToAppended()
    else:
        writer.SetDataModeToBinary()
    writer.Write()


def write_series(directory, name, frames, mode="binary"):
    """frames: (time, dataset) pairs. Writes name.pvd and one file per frame
    into directory; returns the .pvd path."""
    os.makedirs(directory, exist_ok=True)
    entries = []
    for f, (time, data) in enumerate(frames):
        fname = "%s_%04d.%s" % (name, f, "vtu" if isinstance(data, vtkUnstructuredGrid) else "vtp")
        write_dataset(os.path.join(directory, fname), data, mode)
        entries.append((time, fname))
    return write_pvd(os.path.join(directory, name + ".pvd"), entries)


def _piece(points, triangles, cell_ids):
    """The triangles (global point indices) as a polydata over the points
    they use, with vtkOriginalPointIds and vtkOriginalCellIds."""
    point_ids = np.unique(triangles)
    local = np.full(len(points), -1, dtype=np.int64)
    local[point_ids] = np.arange(len(point_ids))
    data = vtkPolyData()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points[point_ids]), deep=1))
    data.SetPoints(vtk_points)
    polys = vtkCellArray()
    polys.SetData(3, numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(local[triangles].ravel()), deep=1))
    data.SetPolys(polys)
    for attributes, name, values in ((data.GetPointData(), "vtkOriginalPointIds", point_ids),
                                     (data.GetCellData(), "vtkOriginalCellIds", cell_ids)):
        ids = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(values, dtype=np.int64), deep=1)
        ids.SetName(name)
        attributes.AddArray(ids)
    return data


def write_pieces(directory, name, frames, pieces=2):
    """frames: (time, vtkPolyData of triangles) pairs. Each frame becomes a
    .pvtp of pieces .vtp files, piece p holding the p-th contiguous range of
    the cells and the points they use (shared points in both); a parallel
    reader gives process p piece p. Other arrays are left out. Returns the .pvd."""
    os.makedirs(directory, exist_ok=True)
    entries = []
    for f, (time, frame) in enumerate(frames):
        points = numpy_support.vtk_to_numpy(frame.GetPoints().GetData())
        triangles = numpy_support.vtk_to_numpy(frame.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        sources = []
        for p, cells in enumerate(np.array_split(np.arange(len(triangles)), pieces)):
            fname = "%s_%04d_%d.vtp" % (name, f, p)
            write_dataset(os.path.join(directory, fname), _piece(points, triangles[cells], cells))
            sources.append('<Piece Source="%s"/>' % fname)
        pvtp = "%s_%04d.pvtp" % (name, f)
        with open(os.path.join(directory, pvtp), "w") as out:
            out.write('<VTKFile type="PPolyData" version="1.0" byte_order="LittleEndian" header_type="UInt64">'
                      '<PPolyData GhostLevel="0">'
                      '<PPointData><PDataArray type="Int64" Name="vtkOriginalPointIds"/></PPointData>'
                      '<PCellData><PDataArray type="Int64" Name="vtkOriginalCellIds"/></PCellData>'
                      '<PPoints><PDataArray type="%s" NumberOfComponents="3"/></PPoints>%s</PPolyData></VTKFile>'
                      % ("Float32" if points.dtype == np.float32 else "Float64", "".join(sources)))
        entries.append((time, pvtp))
    return write_pvd(os.path.join(directory, name + ".pvd"), entries)


def waving_sheet(side, frames=30):
    """(time, vtkPolyData) pairs: a triangulated side x side unit plane
    waving over frames, float32 points."""
    from vtkmodules.vtkFiltersCore import vtkTriangleFilter
    from vtkmodules.vtkFiltersSources import vtkPlaneSource

    plane = vtkPlaneSource()
    plane.SetResolution(side - 1, side - 1)
    triangles = vtkTriangleFilter()
    triangles.SetInputConnection(plane.GetOutputPort())
    triangles.Update()
    base = triangles.GetOutput()
    base.GetPointData().Initialize()
    rest = numpy_support.vtk_to_numpy(base.GetPoints().GetData()).astype(np.float64)
    for f in range(frames):
        xyz = rest.copy()
        xyz[:, 2] = 0.05 * np.sin(8 * xyz[:, 0] + 0.2 * f) * np.cos(5 * xyz[:, 1] - 0.2 * f)
        frame = vtkPolyData()
        frame.DeepCopy(base)
        frame.GetPoints().SetData(numpy_support.numpy_to_vtk(xyz.astype(np.float32), deep=1))
        yield float(f), frame
