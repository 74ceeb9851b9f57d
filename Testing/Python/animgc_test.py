"""Shared set-up of the pvpython tests (run under build/bin/animgc-pvpython)."""
import os
import shutil
import subprocess
import sys
import unittest

SKIP = 77


def workdir():
    path = os.environ.get("ANIMGC_TEST_WORKDIR") or os.path.join(os.getcwd(), "animgc-test")
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def shared_data(*parts):
    """A path in ../shared/data, or exit with CTest's skip code when absent."""
    root = os.environ.get("ANIMGC_SHARED_DATA", "")
    path = os.path.join(root, *parts)
    if not root or not os.path.exists(path):
        print("SKIPPED: reference data not found at %r" % path)
        sys.exit(SKIP)
    return path


def run_pvpython(code, preload_fix=True):
    """Runs code in a fresh pvpython (so errors go to its stderr, as a user
    sees them); returns (exit code, stderr)."""
    if preload_fix:
        command = [os.environ["ANIMGC_LAUNCHER"], "-c", code]
        env = dict(os.environ)
    else:
        command = ["pvpython", "-c", code]
        env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD",)}
        env["PYTHONPATH"] = os.environ.get("PYTHONPATH", "")
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
    return done.returncode, done.stdout + done.stderr


def write_series(work, name, frames, triangles, times=None):
    """Writes frames (N_v x 3 arrays, float64) over fixed triangles as a .pvd
    series of binary .vtp files; returns the .pvd path."""
    import numpy as np
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    from animgc_tools import collection

    def polydata(pts):
        poly = vtkPolyData()
        points = vtkPoints()
        points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(pts, dtype=np.float64), deep=1))
        poly.SetPoints(points)
        cells = vtkCellArray()
        for tri in triangles:
            cells.InsertNextCell(len(tri), tri)
        poly.SetPolys(cells)
        return poly

    return collection.write_series(
        work, name, ((times[f] if times else 0.5 * f, polydata(pts)) for f, pts in enumerate(frames)))


def dataset_arrays(dataset):
    """(association, name) -> (VTK type, components, component names, values)
    of every array; numeric values as their raw bytes, so that equality is
    bit for bit."""
    from vtkmodules.util import numpy_support

    found = {}
    for where, data in (("point", dataset.GetPointData()), ("cell", dataset.GetCellData()),
                        ("field", dataset.GetFieldData())):
        for i in range(data.GetNumberOfArrays()):
            a = data.GetAbstractArray(i)
            if a.IsA("vtkStringArray"):
                values = [a.GetValue(k) for k in range(a.GetNumberOfValues())]
            else:
                values = numpy_support.vtk_to_numpy(a).tobytes()
            names = [a.GetComponentName(c) for c in range(a.GetNumberOfComponents())] if a.HasAComponentName() else []
            found[(where, a.GetName())] = (a.GetDataType(), a.GetNumberOfComponents(), names, values)
    return found


def array_over_time(proxy, times, association, name):
    """An array (association "POINTS" or "CELLS"; name None: the points) of
    proxy's output at every time, in its own type: (frames, tuples, components)."""
    import numpy as np
    from paraview import servermanager
    from vtkmodules.util import numpy_support

    out = []
    for t in times:
        proxy.UpdatePipeline(t)
        data = servermanager.Fetch(proxy)
        data = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
        if name is None:
            array = data.GetPoints().GetData()
        else:
            attributes = data.GetPointData() if association == "POINTS" else data.GetCellData()
            array = attributes.GetArray(name)
        assert array is not None, (name, t)
        v = numpy_support.vtk_to_numpy(array)
        out.append(v.reshape(v.shape[0], -1))
    return np.array(out)


def assert_same_grid(test, original, decoded, cells):
    """decoded is an unstructured grid with original's point type and exactly
    cells, a list of (VTK cell type, point ids)."""
    test.assertEqual(decoded.GetClassName(), "vtkUnstructuredGrid")
    test.assertEqual(decoded.GetPoints().GetDataType(), original.GetPoints().GetDataType())
    test.assertEqual([decoded.GetCellType(c) for c in range(decoded.GetNumberOfCells())], [c for c, _ in cells])
    for c, (_, ids) in enumerate(cells):
        cell = decoded.GetCell(c)
        test.assertEqual([cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())], ids)


def run_mpi(test, code, *args, processes=2):
    """Runs code as a script of `processes` pvbatch processes (mpirun
    animgc-pvbatch --sym) with args; asserts success and returns stdout and
    stderr. Exits with the skip code without mpirun."""
    import tempfile

    mpirun = shutil.which("mpirun")
    if not mpirun:
        print("SKIPPED: no mpirun")
        raise SystemExit(SKIP)
    with tempfile.NamedTemporaryFile("w", suffix=".py", prefix="animgc-mpi-", delete=False) as out:
        out.write(code)
        script = out.name
    pvbatch = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc-pvbatch")
    # This pvpython is an MPI singleton: its Open MPI variables would make
    # the nested mpirun think it runs inside a job.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    done = subprocess.run([mpirun, "--allow-run-as-root", "--oversubscribe", "-np", str(processes), pvbatch, "--sym",
                           script] + [str(a) for a in args], capture_output=True, text=True, timeout=600, env=env)
    os.unlink(script)
    test.assertEqual(done.returncode, 0, done.stdout + done.stderr)
    return done.stdout + done.stderr


def write_collection(work, name, datasets, times, mode="binary"):
    """Writes datasets as a .pvd series (mode "binary" or "appended");
    returns the .pvd path."""
    from animgc_tools import collection

    return collection.write_series(work, name, zip(times, datasets), mode)


def main():
    result = unittest.main(exit=False, verbosity=2).result
    sys.exit(0 if result.wasSuccessful() and result.testsRun > 0 else 1)
