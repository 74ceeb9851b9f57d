"""Simulation outputs as solvers write them, for the real-input tests and benchmarks.

The cases are small numpy runs on a tetrahedral box (a diffusion with a
moving source, a deforming variant, a remeshed one, a P1-DG copy); the
writers are the ones solvers use: meshio (XDMF time series as FEniCS writes
them, AVS UCD series) and VTK's own (Exodus II, legacy .vtk series, .pvd of
.vtu/.vtp/.vti/.vtr/.vts/.pvtu, EnSight Gold). Nothing here is committed
output: every file is generated. (meshio 5.3's Exodus II is left out:
ParaView 5.11's IOSS and legacy Exodus readers read its nodal variables as
garbage, different at every read, although netCDF4 reads them right.)

meshio runs in its own venv (scripts/setup-writers.sh): run
``python -m animgc_tools.solver_outputs KIND FOLDER`` there. The VTK writers
run under pvpython (write_vtk_case).
"""
import os
import sys

import numpy as np


def box_mesh(nx=9, ny=7, nz=4, size=(1.0, 0.75, 0.3)):
    """Points (N x 3) and tetrahedra (M x 4) of a box, six per hexahedron."""
    axes = [np.linspace(0.0, s, n) for s, n in zip(size, (nx, ny, nz))]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    index = np.arange(nx * ny * nz).reshape(nx, ny, nz)
    tets = []
    # The Kuhn split of each cube: six tetrahedra along its main diagonal.
    paths = [(1, 2, 4), (1, 4, 2), (2, 1, 4), (2, 4, 1), (4, 1, 2), (4, 2, 1)]
    for i in range(nx - 1):
        for j in range(ny - 1):
            for k in range(nz - 1):
                def corner(bits):
                    return index[i + (bits & 1), j + ((bits >> 1) & 1), k + ((bits >> 2) & 1)]
                for path in paths:
                    bits, tet = 0, [corner(0)]
                    for step in path:
                        bits |= step
                        tet.append(corner(bits))
                    tets.append(tet)
    return grid, np.array(tets, dtype=np.int64)


def heat_run(points, tets, steps, deforming=False):
    """Per step: (time, points, point fields, cell fields) of a diffusing
    temperature under a moving heat source; the points move when deforming."""
    centres = points[tets].mean(axis=1)
    material = (centres[:, 0] >= 0.5 * points[:, 0].max()).astype(np.int32)
    frames = []
    for s in range(steps):
        t = 0.05 * (s + 1)
        source = np.array([0.2 + 0.6 * s / max(steps - 1, 1), 0.4, 0.3])
        r2 = ((points - source) ** 2).sum(axis=1)
        temperature = 300.0 + 80.0 * np.exp(-r2 / (0.02 + 0.1 * t)) * (1.0 - np.exp(-4.0 * t))
        displacement = np.zeros_like(points)
        if deforming:
            displacement[:, 2] = 0.04 * np.sin(np.pi * points[:, 0]) * np.sin(2.0 * np.pi * t)
        velocity = np.zeros_like(points)
        velocity[:, 2] = 0.04 * np.sin(np.pi * points[:, 0]) * 2.0 * np.pi * np.cos(2.0 * np.pi * t)
        flux = np.abs(np.gradient(temperature)[tets].mean(axis=1)).astype(np.float32)
        frames.append({
            "time": t,
            "points": points + displacement,
            "point_data": {"Temperature": temperature, "Displacement": displacement, "Velocity": velocity},
            "cell_data": {"Flux": flux, "MaterialId": material},
        })
    return frames


def remeshed_run(steps, box=(5, 4, 3), growth=1):
    """A mesh that changes every step (as AMR or remeshing gives): step s
    has a box of box[0] + growth x s points along x, with a temperature
    point field and density, pressure and energy cell fields."""
    frames = []
    for s in range(steps):
        points, tets = box_mesh(nx=box[0] + growth * s, ny=box[1], nz=box[2])
        t = 0.1 * (s + 1)
        temperature = 300.0 + 50.0 * np.sin(3.0 * points[:, 0] + t)
        centres = points[tets].mean(axis=1)
        density = (1.0 + 0.1 * centres[:, 1] * t).astype(np.float64)
        pressure = 1e5 * (1.0 + 0.2 * np.exp(-((centres[:, 0] - 0.3 * t) ** 2) / 0.05) * np.cos(4.0 * centres[:, 2]))
        energy = pressure / (0.4 * density)
        frames.append({"time": t, "points": points, "tets": tets, "point_data": {"Temperature": temperature},
                       "cell_data": {"Density": density, "Pressure": pressure, "Energy": energy}})
    return frames


def dg_copy(points, tets, frames):
    """The P1-DG layout FEniCS writes: every cell's points apart (4 per
    tetrahedron), the fields sampled at them, each cell's values moved by
    a jump of up to 0.1 % of the field's range (smooth over the cells'
    centres), as a DG solution is discontinuous between cells."""
    dg_points = points[tets].reshape(-1, 3)
    dg_tets = np.arange(dg_points.shape[0], dtype=np.int64).reshape(-1, 4)
    centres = points[tets].mean(axis=1)
    shape = np.sin(7.0 * centres[:, 0] + 3.0 * centres[:, 1]) * np.cos(5.0 * centres[:, 2] + 11.0 * centres[:, 0])
    out = []
    for frame in frames:
        temperature = frame["point_data"]["Temperature"]
        jump = 1e-3 * float(np.ptp(temperature)) * shape
        out.append({"time": frame["time"], "points": dg_points,
                    "point_data": {"Temperature": (temperature[tets] + jump[:, None]).reshape(-1)},
                    "cell_data": {}})
    return dg_points, dg_tets, out


# ---- meshio writers (run in the writers' venv) ----------------------------

def write_xdmf(folder, points, tets, frames, name="heat"):
    """An XDMF time series (meshio.xdmf.TimeSeriesWriter, FEniCS's layout: one
    mesh, then each step's fields) with its HDF5 heavy data."""
    import meshio
    path = os.path.abspath(os.path.join(folder, name + ".xdmf"))
    # meshio 5.3 opens the .h5 beside the working directory, not beside the .xdmf.
    here = os.getcwd()
    os.chdir(os.path.dirname(path))
    try:
        with meshio.xdmf.TimeSeriesWriter(os.path.basename(path)) as writer:
            writer.write_points_cells(points, [("tetra", tets)])
            for frame in frames:
                writer.write_data(frame["time"], point_data=frame["point_data"],
                                  cell_data={k: [v] for k, v in frame["cell_data"].items()})
    finally:
        os.chdir(here)
    return path


def write_ucd_series(folder, frames, name="UCD"):
    """One AVS UCD file per step, UCD_0000.inp ..., as AVSucdSeriesReader groups them."""
    import meshio
    paths = []
    for s, frame in enumerate(frames):
        path = os.path.join(folder, "%s_%04d.inp" % (name, s))
        mesh = meshio.Mesh(frame["points"], [("tetra", frame["tets"])], point_data=frame["point_data"],
                           cell_data={k: [v] for k, v in frame["cell_data"].items()})
        meshio.write(path, mesh, file_format="avsucd")
        paths.append(path)
    return paths


# The sizes of the cases: "test" (small, for the test suite) and "bench"
# (the shapes of the solver outputs issue 31 measured: a 21-step Exodus run
# of about 3,800 points, a 5-step P1-DG checkpoint of 3,072 cells, a
# 251-step diffusion series of 864 points, an 11-step remeshed run of
# 5-9k points, an image-data sequence). Per case: box points along x, y, z
# and the steps.
SIZES = {
    "test": {"box": (9, 7, 4), "exodus": 10, "legacy": 8, "xdmf": 12, "xdmf-dg": 5, "xml": 8, "ensight": 6,
             "dg-box": (9, 7, 4), "legacy-box": (9, 7, 4), "ucd": (6, (5, 4, 3), 1), "grid": ((12, 9, 5), 6)},
    "bench": {"box": (22, 13, 13), "exodus": 21, "legacy": 251, "xdmf": 12, "xdmf-dg": 5, "xml": 8, "ensight": 6,
              "dg-box": (9, 9, 9), "legacy-box": (12, 9, 8), "ucd": (11, (25, 14, 14), 2), "grid": ((48, 40, 24), 12)},
}


def write_meshio_case(kind, folder, size="test"):
    os.makedirs(folder, exist_ok=True)
    sizes = SIZES[size]
    points, tets = box_mesh(*sizes["box"])
    if kind == "xdmf":
        return [write_xdmf(folder, points, tets, heat_run(points, tets, sizes["xdmf"]))]
    if kind == "xdmf-dg":
        points, tets = box_mesh(*sizes["dg-box"])
        dg_points, dg_tets, frames = dg_copy(points, tets, heat_run(points, tets, sizes["xdmf-dg"]))
        return [write_xdmf(folder, dg_points, dg_tets, frames, name="dg")]
    if kind == "ucd":
        steps, box, growth = sizes["ucd"]
        return write_ucd_series(folder, remeshed_run(steps, box, growth))
    raise SystemExit("unknown meshio case %r (xdmf, xdmf-dg, ucd)" % kind)


def write_meshio_case_in_venv(kind, folder, size="test"):
    """write_meshio_case run in the writers' venv (scripts/setup-writers.sh,
    made on first use); returns the files written."""
    import subprocess
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    done = subprocess.run(["bash", os.path.join(root, "scripts", "setup-writers.sh")],
                          capture_output=True, text=True, timeout=900)
    if done.returncode != 0:
        raise RuntimeError("setup-writers.sh failed: " + done.stderr[-2000:])
    python = done.stdout.strip().splitlines()[-1]
    env = dict(os.environ, PYTHONPATH=os.path.join(root, "Python"))
    env.pop("LD_PRELOAD", None)
    done = subprocess.run([python, "-m", "animgc_tools.solver_outputs", kind, folder, size],
                          capture_output=True, text=True, env=env, timeout=600)
    if done.returncode != 0:
        raise RuntimeError("the meshio writer failed: " + done.stderr[-2000:])
    return done.stdout.split()


# ---- VTK writers (run under pvpython) -------------------------------------

def to_vtk_grid(points, tets, point_data, cell_data):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkUnstructuredGrid, VTK_TETRA
    grid = vtkUnstructuredGrid()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=1))
    grid.SetPoints(vtk_points)
    cells = vtkCellArray()
    offsets = numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 4 * len(tets) + 1, 4, dtype=np.int64), deep=1)
    connectivity = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(tets.reshape(-1), dtype=np.int64), deep=1)
    cells.SetData(offsets, connectivity)
    grid.SetCells(VTK_TETRA, cells)
    for where, data in ((grid.GetPointData(), point_data), (grid.GetCellData(), cell_data)):
        for name, values in data.items():
            array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=1)
            array.SetName(name)
            where.AddArray(array)
    return grid


def write_vtk_case(kind, folder, size="test"):
    """Writes a case with VTK's writers; returns the file a user opens."""
    os.makedirs(folder, exist_ok=True)
    sizes = SIZES[size]
    points, tets = box_mesh(*sizes["box"])
    if kind in ("exodus", "exodus-deforming"):
        return write_exodus(folder, points, tets,
                            heat_run(points, tets, sizes["exodus"], deforming=kind.endswith("deforming")))
    if kind == "legacy":
        points, tets = box_mesh(*sizes["legacy-box"])
        return write_legacy_series(folder, points, tets, heat_run(points, tets, sizes["legacy"]))
    if kind in ("vti", "vtr", "vts"):
        dims, steps = sizes["grid"]
        return write_structured_pvd(folder, kind, steps, dims)
    if kind in ("vtu", "vtp", "pvtu"):
        return write_xml_pvd(folder, kind, points, tets, heat_run(points, tets, sizes["xml"], deforming=True))
    if kind == "ensight":
        return write_ensight(folder, points, tets, heat_run(points, tets, sizes["ensight"]))
    raise SystemExit("unknown VTK case %r" % kind)


def write_xml_pvd(folder, kind, points, tets, frames):
    """A .pvd of .vtu files, of .vtp files (the box's surface), or of .pvtu
    files of two pieces each, by VTK's XML writers."""
    from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
    from vtkmodules.vtkIOParallelXML import vtkXMLPUnstructuredGridWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter, vtkXMLUnstructuredGridWriter
    from animgc_tools import collection
    entries = []
    for s, frame in enumerate(frames):
        data = to_vtk_grid(frame["points"], tets, frame["point_data"], frame["cell_data"])
        name = "heat_%d.%s" % (s, kind)
        if kind == "vtp":
            surface = vtkGeometryFilter()
            surface.SetInputData(data)
            surface.Update()
            data = surface.GetOutput()
            writer = vtkXMLPolyDataWriter()
        elif kind == "pvtu":
            writer = vtkXMLPUnstructuredGridWriter()
            writer.SetNumberOfPieces(2)
            writer.SetStartPiece(0)
            writer.SetEndPiece(1)
        else:
            writer = vtkXMLUnstructuredGridWriter()
        writer.SetInputData(data)
        writer.SetFileName(os.path.join(folder, name))
        writer.SetDataModeToBinary()
        writer.Write()
        entries.append((frame["time"], name))
    return collection.write_pvd(os.path.join(folder, "heat.pvd"), entries)


def write_ensight(folder, points, tets, frames):
    """An EnSight Gold case (geometry and variables per step) by vtkEnSightWriter."""
    from vtkmodules.vtkCommonCore import vtkIntArray
    from vtkmodules.vtkIOParallel import vtkEnSightWriter
    writer = vtkEnSightWriter()
    writer.SetPath(folder)
    writer.SetBaseName("heat")
    for s, frame in enumerate(frames):
        data = to_vtk_grid(frame["points"], tets, {"Temperature": frame["point_data"]["Temperature"]},
                           {"Flux": frame["cell_data"]["Flux"].astype(np.float64)})
        parts = vtkIntArray()
        parts.SetName("BlockId")
        parts.SetNumberOfTuples(data.GetNumberOfCells())
        parts.Fill(1)
        data.GetCellData().AddArray(parts)
        writer.SetInputData(data)
        writer.SetTimeStep(s)
        writer.Write()
    # The case file as WriteCaseFile lays it out (the mesh does not move: one
    # geometry file), written here: VTK 9.1's WriteCaseFile leaves its file
    # unflushed until the process exits.
    path = os.path.join(folder, "heat.0.case")
    with open(path, "w") as case:
        case.write("FORMAT\ntype: ensight gold\n\nGEOMETRY\nmodel: heat.0.00000.geo\n\nVARIABLE\n"
                   "scalar per node: 1 Temperature_n heat.0.*****_n.Temperature\n"
                   "scalar per element: 1 Flux_c heat.0.*****_c.Flux\n\nTIME\ntime set: 1\n"
                   "number of steps: %d\nfilename start number: 00000\nfilename increment: 00001\ntime values:\n%s\n"
                   % (len(frames), " ".join("%.6f" % f["time"] for f in frames)))
    return path


def write_exodus(folder, points, tets, frames):
    """Exodus II with two element blocks (by MaterialId) over the steps, by
    vtkExodusIIWriter from a time-aware source of the frames."""
    from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
    from vtkmodules.vtkIOExodus import vtkExodusIIWriter
    from vtkmodules.vtkCommonCore import vtkIntArray

    material = frames[0]["cell_data"]["MaterialId"]
    blocks = [np.flatnonzero(material == m) for m in (0, 1)]
    times = [f["time"] for f in frames]

    class Frames(VTKPythonAlgorithmBase):
        def __init__(self):
            VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1, outputType="vtkMultiBlockDataSet")

        def RequestInformation(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            info.Set(sddp.TIME_STEPS(), times, len(times))
            info.Set(sddp.TIME_RANGE(), [times[0], times[-1]], 2)
            return 1

        def RequestData(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            t = info.Get(sddp.UPDATE_TIME_STEP()) if info.Has(sddp.UPDATE_TIME_STEP()) else times[0]
            frame = frames[int(np.argmin(np.abs(np.array(times) - t)))]
            output = vtkMultiBlockDataSet.GetData(outInfo)
            output.SetNumberOfBlocks(len(blocks))
            for b, cells in enumerate(blocks):
                used = np.unique(tets[cells])
                local = np.full(len(points), -1, dtype=np.int64)
                local[used] = np.arange(len(used))
                grid = to_vtk_grid(frame["points"][used], local[tets[cells]],
                                   {k: v[used] for k, v in frame["point_data"].items()},
                                   {"Flux": frame["cell_data"]["Flux"][cells]})
                # The writer numbers the nodes (each block's its own) and takes the block ids from ObjectId.
                block_id = vtkIntArray()
                block_id.SetName("ObjectId")
                block_id.SetNumberOfTuples(len(cells))
                block_id.Fill(b + 1)
                grid.GetCellData().AddArray(block_id)
                output.SetBlock(b, grid)
            output.GetInformation().Set(output.DATA_TIME_STEP(), frame["time"])
            return 1

    source = Frames()
    writer = vtkExodusIIWriter()
    writer.SetInputConnection(source.GetOutputPort())
    path = os.path.join(folder, "heat.e")
    writer.SetFileName(path)
    writer.WriteAllTimeStepsOn()
    writer.Write()
    return path


def write_legacy_series(folder, points, tets, frames):
    """A legacy-VTK file per step, heat_0.vtk ..., as a diffusion code writes them."""
    from vtkmodules.vtkIOLegacy import vtkUnstructuredGridWriter
    paths = []
    for s, frame in enumerate(frames):
        path = os.path.join(folder, "heat_%d.vtk" % s)
        writer = vtkUnstructuredGridWriter()
        writer.SetInputData(to_vtk_grid(frame["points"], tets, frame["point_data"], frame["cell_data"]))
        writer.SetFileName(path)
        writer.SetFileTypeToBinary()
        writer.Write()
        paths.append(path)
    return paths[0]


def write_structured_pvd(folder, kind, steps=6, dims=(12, 9, 5)):
    """A .pvd of image, rectilinear or structured grids with a travelling wave."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkRectilinearGrid, vtkStructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLRectilinearGridWriter, vtkXMLStructuredGridWriter
    from animgc_tools import collection
    xs, ys, zs = (np.linspace(0.0, 1.0, dims[0]) ** 1.2, np.linspace(0.0, 0.7, dims[1]), np.linspace(0.0, 0.3, dims[2]))
    grid_points = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).transpose(2, 1, 0, 3).reshape(-1, 3)
    entries = []
    for s in range(steps):
        t = 0.1 * (s + 1)
        if kind == "vti":
            data = vtkImageData()
            data.SetDimensions(*dims)
            data.SetOrigin(0.5, -0.25, 0.0)
            data.SetSpacing(1.2 / dims[0], 0.72 / dims[1], 0.375 / dims[2])  # 0.1, 0.08, 0.075 at the test size
            at = np.array([data.GetPoint(i) for i in range(data.GetNumberOfPoints())])
            writer = vtkXMLImageDataWriter()
        elif kind == "vtr":
            data = vtkRectilinearGrid()
            data.SetDimensions(*dims)
            for setter, axis in ((data.SetXCoordinates, xs), (data.SetYCoordinates, ys), (data.SetZCoordinates, zs)):
                setter(numpy_support.numpy_to_vtk(axis.astype(np.float32), deep=1))
            at = grid_points
            writer = vtkXMLRectilinearGridWriter()
        else:
            data = vtkStructuredGrid()
            data.SetDimensions(*dims)
            moved = grid_points.copy()
            moved[:, 2] += 0.02 * np.sin(2.0 * np.pi * (moved[:, 0] - t))
            vtk_points = vtkPoints()
            vtk_points.SetData(numpy_support.numpy_to_vtk(moved, deep=1))
            data.SetPoints(vtk_points)
            at = moved
            writer = vtkXMLStructuredGridWriter()
        wave = np.sin(4.0 * at[:, 0] - 3.0 * t) * np.cos(3.0 * at[:, 1] + 2.0 * at[:, 2])
        array = numpy_support.numpy_to_vtk(wave.astype(np.float32), deep=1)
        array.SetName("Wave")
        data.GetPointData().AddArray(array)
        cells = numpy_support.numpy_to_vtk(np.arange(data.GetNumberOfCells(), dtype=np.int32), deep=1)
        cells.SetName("CellNumber")
        data.GetCellData().AddArray(cells)
        name = "grid_%d.%s" % (s, kind)
        writer.SetInputData(data)
        writer.SetFileName(os.path.join(folder, name))
        writer.SetDataModeToBinary()  # inline: Debian's expat misreads appended data (../shared/platform.md)
        writer.Write()
        entries.append((t, name))
    return collection.write_pvd(os.path.join(folder, "grid.pvd"), entries)


if __name__ == "__main__":
    if len(sys.argv) not in (3, 4):
        raise SystemExit("usage: python -m animgc_tools.solver_outputs KIND FOLDER [test|bench]")
    for written in write_meshio_case(*sys.argv[1:]):
        print(written)
