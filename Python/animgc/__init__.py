"""AnimGC from pvpython: compress, decompress, compare and rate-distortion curves.

    import animgc
    figures = animgc.compress("cow.pvd", "cow.agc", method="S-CPCA", target_kg=0.5)
    metrics = animgc.compare("cow.pvd", "cow.agc")
    table = animgc.rd_curve("cow.pvd", methods=["PCA", "S-CPCA"], rates=[1, 2, 4], png="rd.png")

Every function takes a ParaView source proxy or a path: a .pvd, a .agc, any
file ParaView opens, a directory of numbered frames (frame_0001.vtp, .vtu,
.obj, .ply, .vtk) or a glob pattern of them. Importing the package loads the
AnimGC plugin when ParaView has not already (build/bin/animgc-pvpython loads
it by itself). Figures are those the plugin's filters report: the writer's
for sizes and rates, the Animation Distortion filter's for errors.
"""
from .comparison import blocks, compare
from .compression import METHODS, compress, decompress, info
from .curves import plot_rd, rd_curve
from .errors import UserError
from .inputs import numbered_frames, open_input
from .plugin import load_plugin
from .scratch import remove_scratch_directories, scratch_directory

__all__ = ["UserError", "load_plugin", "open_input", "numbered_frames", "compress", "decompress", "compare", "blocks", "info",
           "rd_curve", "plot_rd", "scratch_directory", "remove_scratch_directories", "METHODS", "ERROR_FIELD_PRESET"]

#: The colour map the tutorial and the CLI use for error fields.
ERROR_FIELD_PRESET = "Inferno (matplotlib)"
