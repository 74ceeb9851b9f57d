"""A running simulation that hands every step to ParaView Catalyst, whose
pipeline (agc_pipeline.py) appends the steps to an AnimGC file window by
window. After each completed window the file on disk is complete, so a run
that stops (a crash, a batch system's time limit) keeps the windows it wrote.

The solver stands in for a solver's time loop (numpy only): a thin plate of
triangles, clamped at both ends, hit by a pressure pulse that travels across
it (explicit wave equation for its deflection) while a moving heat source
warms it (explicit heat equation). Each step gives the deformed points, point
arrays Displacement (3), Velocity (3) and Temperature (1) and the cell array
Slope (1, per triangle).

    animgc-pvbatch examples/insitu/plate_simulation.py OUT.agc
        [--steps 60] [--grid 41] [--frames-per-window 10] [--max-vertex-error 1e-4]
        [--array-error-bound 1e-3] [--stop-after K] [--reference REF.npz]

--stop-after K ends the process after step K without finishing anything, as
a crash does. --reference saves the frames the solver gave (npz), to compare
the file with."""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def plate(nx=41, ny=21, length=4.0, width=2.0):
    """Grid points (z = 0) and the triangles of each grid square."""
    x, y = np.meshgrid(np.linspace(0, length, nx), np.linspace(0, width, ny), indexing="ij")
    points = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    index = np.arange(nx * ny).reshape(nx, ny)
    a, b, c, d = index[:-1, :-1].ravel(), index[1:, :-1].ravel(), index[1:, 1:].ravel(), index[:-1, 1:].ravel()
    triangles = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return points, triangles, (nx, ny), length / (nx - 1)


def laplacian(u, h):
    """Five-point Laplacian inside the grid; zero on its border."""
    out = np.zeros_like(u)
    out[1:-1, 1:-1] = (u[2:, 1:-1] + u[:-2, 1:-1] + u[1:-1, 2:] + u[1:-1, :-2] - 4 * u[1:-1, 1:-1]) / (h * h)
    return out


class PlateSolver:
    def __init__(self, nx=41):
        self.points, self.triangles, self.shape, self.h = plate(nx, (nx - 1) // 2 + 1)
        # The largest stable step of both explicit schemes (wave: c dt / h = 0.5; heat: kappa dt / h^2 = 0.2).
        self.dt, self.time = min(0.5 * self.h, 0.2 * self.h * self.h / 0.04), 0.0
        self.w = np.zeros(self.shape)       # deflection
        self.w_old = np.zeros(self.shape)
        self.T = np.full(self.shape, 20.0)  # temperature
        x = self.points[:, 0].reshape(self.shape)
        y = self.points[:, 1].reshape(self.shape)
        self.x, self.y = x, y

    def step(self):
        dt, h, t = self.dt, self.h, self.time + self.dt
        pulse = -0.02 * np.exp(-((self.x - (0.4 + 0.8 * t)) / 0.25) ** 2) * (t < 4.0)
        # Leapfrog for w_tt = c^2 lap w - damping w_t + pulse (c = 1).
        velocity = (self.w - self.w_old) / dt
        w_new = 2 * self.w - self.w_old + dt * dt * (laplacian(self.w, h) - 0.2 * velocity + pulse)
        w_new[0, :] = w_new[-1, :] = w_new[:, 0] = w_new[:, -1] = 0.0
        self.w_old, self.w = self.w, w_new
        # Explicit heat equation (kappa = 0.04, stable below kappa dt / h^2 = 0.25), 20 degrees at both ends.
        source = 40.0 * np.exp(-((self.x - (4.0 - 0.7 * t)) ** 2 + (self.y - 1.0 - 0.5 * np.sin(t)) ** 2) / 0.08)
        self.T = self.T + dt * (0.04 * laplacian(self.T, h) + source)
        self.T[0, :] = self.T[-1, :] = 20.0
        self.time = t

    def frame(self):
        """Points, point arrays and cell arrays of the current step."""
        w = self.w.ravel()
        displacement = np.zeros((w.size, 3))
        displacement[:, 2] = w
        velocity = np.zeros((w.size, 3))
        velocity[:, 2] = ((self.w - self.w_old) / self.dt).ravel()
        p = self.points + displacement
        e1 = p[self.triangles[:, 1]] - p[self.triangles[:, 0]]
        e2 = p[self.triangles[:, 2]] - p[self.triangles[:, 0]]
        normal = np.cross(e1, e2)
        slope = np.linalg.norm(normal[:, :2], axis=1) / np.abs(normal[:, 2])
        return p, {"Displacement": displacement, "Velocity": velocity, "Temperature": self.T.ravel().copy()}, {"Slope": slope}


def to_grid(grid, points, point_arrays, cell_arrays, triangles):
    """The step as the vtkUnstructuredGrid Catalyst is given (built once, updated in place)."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import VTK_TRIANGLE, vtkCellArray

    if grid.GetNumberOfCells() == 0:
        cells = vtkCellArray()
        cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(triangles) + 1, 3), deep=True),
                      numpy_support.numpy_to_vtkIdTypeArray(triangles.ravel().astype(np.int64), deep=True))
        grid.SetCells(VTK_TRIANGLE, cells)
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(points.astype(np.float32), deep=True))
    grid.SetPoints(vtk_points)
    for data, arrays in ((grid.GetPointData(), point_arrays), (grid.GetCellData(), cell_arrays)):
        for name, values in arrays.items():
            array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float32), deep=True)
            array.SetName(name)
            data.AddArray(array)
    grid.Modified()


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output")
    parser.add_argument("--steps", type=int, default=60)
    parser.add_argument("--grid", type=int, default=41, help="points along the plate's length (odd)")
    parser.add_argument("--frames-per-window", type=int, default=10)
    parser.add_argument("--max-vertex-error", type=float, default=1e-4)
    parser.add_argument("--array-error-bound", type=float, default=1e-3)
    parser.add_argument("--stop-after", type=int, default=0)
    parser.add_argument("--reference")
    args = parser.parse_args(argv)

    # The pipeline script reads its settings from the environment (a
    # Catalyst 1 adaptor, as this bridge is, passes a script no arguments).
    os.environ["ANIMGC_INSITU_FILE"] = os.path.abspath(args.output)
    os.environ["ANIMGC_INSITU_FRAMES_PER_WINDOW"] = str(args.frames_per_window)
    os.environ["ANIMGC_INSITU_MAX_VERTEX_ERROR"] = repr(args.max_vertex_error)
    os.environ["ANIMGC_INSITU_ARRAY_ERROR_BOUND"] = repr(args.array_error_bound)
    from paraview.catalyst import bridge
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid

    bridge.initialize()
    bridge.add_pipeline(os.path.join(HERE, "agc_pipeline.py"), 2)
    solver, grid = PlateSolver(args.grid), vtkUnstructuredGrid()
    reference = {"times": [], "points": [], "Temperature": [], "Slope": []}
    for n in range(args.steps):
        solver.step()
        points, point_arrays, cell_arrays = solver.frame()
        to_grid(grid, points, point_arrays, cell_arrays, solver.triangles)
        bridge.coprocess(solver.time, n, grid, name="input")
        if args.reference:  # rewritten every step, so that a stopped run has it too
            reference["times"].append(solver.time)
            reference["points"].append(points.astype(np.float32))
            reference["Temperature"].append(point_arrays["Temperature"].astype(np.float32))
            reference["Slope"].append(cell_arrays["Slope"].astype(np.float32))
            np.savez(args.reference, **{k: np.asarray(v) for k, v in reference.items()})
        print("step %d t = %.3f max |w| %.4f" % (n + 1, solver.time, np.abs(solver.w).max()), flush=True)
        if n + 1 == args.stop_after:
            os._exit(3)  # as a crash: nothing finished, nothing flushed
    bridge.finalize()


if __name__ == "__main__":
    main(sys.argv[1:])
