"""animgc: compress, decompress, inspect and compare mesh animations from the shell.

Run through build/bin/animgc (pvpython with the plugin). Exit codes: 0 ok,
1 a user error (one line on stderr), 2 an internal error.
"""
import argparse
import json
import os
import sys

# pvpython routes sys.stdout and sys.stderr through VTK's output window
# (where stderr counts as an error); the command line writes to the file
# descriptors themselves.
OUT = open(1, "w", closefd=False)
ERR = open(2, "w", closefd=False)


def _progress(label):
    shown = [-1]

    def report(fraction):
        percent = int(100 * fraction)
        if percent // 10 != shown[0] // 10:
            shown[0] = percent
            print("animgc: %s %3d %%" % (label, percent), file=sys.stderr, flush=True)
    return report


def _properties(pairs):
    """Writer properties from NAME=VALUE (numbers become numbers)."""
    settings = {}
    for pair in pairs or []:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise ValueError("--set takes NAME=VALUE, not '%s'" % pair)
        for kind in (int, float):
            try:
                value = kind(value)
                break
            except ValueError:
                pass
        settings[name] = value
    return settings


def _array_errors(pairs):
    """--array-error NAME=VALUE options as {name: bound}."""
    import animgc

    bounds = {}
    for pair in pairs or []:
        name, _, value = pair.partition("=")
        try:
            bounds[name] = float(value)
        except ValueError:
            raise animgc.UserError("--array-error wants NAME=VALUE with a number, not '%s'" % pair)
        if not name or not bounds[name] > 0:
            raise animgc.UserError("--array-error wants a name and a positive bound, not '%s'" % pair)
    return bounds


def _numbers(text, name):
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError("%s takes numbers separated by commas, not '%s'" % (name, text))


def _print_table(rows, keys):
    widths = [max(len(k), *(len("%.6g" % r[k] if isinstance(r[k], float) else str(r[k])) for r in rows)) for k in keys]
    print("  ".join(k.ljust(w) for k, w in zip(keys, widths)))
    for r in rows:
        print("  ".join((("%.6g" % r[k]) if isinstance(r[k], float) else str(r[k])).ljust(w) for k, w in zip(keys, widths)))


def _print_figures(figures):
    for key, value in figures.items():
        print("%-28s %s" % (key, ("%.6g" % value) if isinstance(value, float) else value))


def _print_tree(node, indent):
    """A block's dataset tree: each node's type and name, each leaf's points and cells."""
    name = " '%s'" % node["name"] if node["name"] is not None else ""
    counts = " (%d points, %d cells)" % (node["points"], node["cells"]) if "points" in node else ""
    print("%s%s%s%s" % (indent, node["type"], name, counts))
    for child in node.get("children", []):
        _print_tree(child, indent + "  ")


def _print_info(d):
    print("%s: %d bytes, %d frames (t = %g .. %g), %.4f bits per vertex-frame (geometry %d bytes)" % (
        d["file"], d["file_bytes"], d["frames"], d["times"][0] if d["times"] else 0, d["times"][-1] if d["times"] else 0,
        d["bits_per_vertex_frame"], d["geometry_bytes"]))
    if d["truncation"]:
        print("truncated: " + d["truncation"])
    for i, b in enumerate(d["blocks"]):
        line = "block %d: frames %d..%d, %d points, %d cells, %s, %s, %d bits, energy %g %%, components %s" % (
            i, b["first_frame"], b["first_frame"] + b["frames"] - 1, b["points"], b["cells"], b["dataset"], b["method"],
            b["quantization_bits"], b["energy_threshold"], b["components_per_cluster"])
        print(line)
        if b.get("point_reference"):
            print("  points: a reference stored once plus the array %s (no geometry coded)" % b["point_reference"])
        elif b.get("point_reference") == "" and b.get("points_implied"):
            print("  points: the same in every frame, implied by the tree's grids (none stored)")
        elif b.get("point_reference") == "" and b.get("point_bound"):
            print("  points: one frame, coded by prediction within %.6g (no geometry coded)" % b["point_bound"])
        elif b.get("point_reference") == "":
            print("  points: the same in every frame, stored once exactly (no geometry coded)")
        if b.get("tree"):
            _print_tree(b["tree"], "  ")
        for a in b["arrays"]:
            coding = "within %.6g (%d basis vectors)" % (a["error_bound"], a["basis_vectors"]) \
                if a["coding"] == "bounded" else "exact"
            print("  %s array %s, %d components, %s, %s, %d bytes" % (
                a["association"], a["name"], a["components"], "constant" if a["constant"] else "per frame", coding,
                a["bytes"]))
        if "layers" in b:
            l = b["layers"]
            print("  layers: spatial %d/%d, temporal %d/%d, quality %d/%d (decoded/written)" % (
                l["decoded_spatial"], l["spatial"], l["decoded_temporal"], l["temporal"], l["decoded_quality"],
                l["quality"]))
    if d["objects"]:
        print("objects: %d coded (%d static)" % (d["objects"], d["static_objects"]))
    print("chunks:")
    for c in d["chunks"]:
        print("  %-4s at %10d  %10d bytes" % (c["type"], c["offset"], c["bytes"]))


def parser():
    p = argparse.ArgumentParser(prog="animgc", description=(
        "Compress the geometry of mesh animations into .agc files, play them back, and measure the error. "
        "Inputs: a .pvd, a .agc, any file ParaView reads, or a directory (or glob) of numbered frames "
        "(frame_0001.vtp, .vtu, .vtk, .obj, .ply)."))
    p.add_argument("--verbose", action="store_true", help="show ParaView's own messages")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    c = sub.add_parser("compress", help="write a .agc file", description="Compress IN into the .agc file OUT.")
    c.add_argument("input", metavar="IN")
    c.add_argument("output", metavar="OUT.agc")
    c.add_argument("--method", default="S-CPCA", help="PCA, CPCA, S-CPCA (default), OPCA, M-OPCA, G-PCA or SVD")
    # Which targets combine (KG with a max error does) is the writer's to say.
    target = c.add_argument_group("rate control")
    target.add_argument("--target-bpvf", type=float, help="bits per vertex per frame of the whole file to stay within")
    target.add_argument("--target-kg", type=float, help="KG error (%%) not to exceed")
    target.add_argument("--max-error", type=float, help="largest vertex error allowed, in the data's units")
    arrays = c.add_argument_group("point and cell arrays")
    arrays.add_argument("--array-error-bound", type=float, metavar="FRACTION",
                        help="largest error of any array value as a fraction of its array's range "
                             "(default 1e-4; 0 stores every array exactly)")
    arrays.add_argument("--array-error", action="append", metavar="NAME=VALUE",
                        help="an absolute error bound for one array, in its units (repeatable)")
    arrays.add_argument("--lossless-array", action="append", metavar="NAME",
                        help="an array to store exactly (repeatable)")
    c.add_argument("--threads", type=int, metavar="N",
                   help="threads of the encoder (default 0: one per core); the file does not depend on it")
    windows = c.add_argument_group("windows (memory that follows a window of frames, not the sequence)")
    windows.add_argument("--frames-per-window", type=int, metavar="W",
                         help="code the sequence as windows of W frames, each encoded as soon as it is read "
                              "(default 0: the most that fit --memory-budget, the whole sequence when it fits)")
    windows.add_argument("--memory-budget", type=float, metavar="MIB",
                         help="with --frames-per-window 0: the memory a window and its encode may take "
                              "(default 0: half the machine's memory)")
    windows.add_argument("--share-coefficients", action="store_true",
                         help="PCA with windows: read the input twice, so that the windows after the first code no "
                              "coefficients of their own (a file close to one block's instead of 1.4-3.6 times it)")
    c.add_argument("--all-metrics", action="store_true",
                   help="report every metric of compare (STED, AISTED, DMPD, ...), not only the errors the encoder "
                        "measured (KG, max, RMS): reads both sequences again")
    c.add_argument("--set", action="append", metavar="NAME=VALUE",
                   help="another writer property, e.g. --set QuantizationBits=14 (repeatable)")
    c.add_argument("--json", action="store_true", help="print the figures as JSON")

    d = sub.add_parser("decompress", help="write a .pvd series from a .agc file")
    d.add_argument("input", metavar="IN.agc")
    d.add_argument("output", metavar="OUT.pvd")

    i = sub.add_parser("info", help="header, blocks, layers, objects and chunks of a .agc file")
    i.add_argument("input", metavar="FILE.agc")
    i.add_argument("--json", action="store_true")

    m = sub.add_parser("compare", help="every distortion metric of B against A")
    m.add_argument("original", metavar="A")
    m.add_argument("reconstructed", metavar="B")
    m.add_argument("--json", action="store_true")

    r = sub.add_parser("rd", help="rate-distortion points and a plot")
    r.add_argument("input", metavar="IN")
    r.add_argument("--methods", default="PCA,S-CPCA", help="comma-separated (default PCA,S-CPCA)")
    r.add_argument("--rates", default="0.5,1,2,4", help="target bits per vertex-frame of the file, comma-separated")
    r.add_argument("--png", help="write the KG-error plot here")
    r.add_argument("--workdir", help="keep the .agc files here")
    r.add_argument("--json", action="store_true")
    return p


def run(args):
    import animgc

    if args.command == "compress":
        properties = _properties(args.set)
        for name, value in (("Threads", args.threads), ("FramesPerWindow", args.frames_per_window),
                            ("MemoryBudget", args.memory_budget),
                            ("ShareCoefficients", 1 if args.share_coefficients else None)):
            if value is not None:
                properties[name] = value
        figures = animgc.compress(args.input, args.output, method=args.method, target_bpvf=args.target_bpvf,
                                  target_kg=args.target_kg, max_error=args.max_error,
                                  progress=_progress("compress"), array_error_bound=args.array_error_bound,
                                  array_errors=_array_errors(args.array_error), lossless_arrays=args.lossless_array,
                                  all_metrics=args.all_metrics, **properties)
        print(json.dumps(figures, indent=1)) if args.json else _print_figures(figures)
    elif args.command == "decompress":
        if not os.path.isfile(args.input) or not args.input.endswith(".agc"):
            raise animgc.UserError("decompress reads a .agc file: '%s'" % args.input)
        done = animgc.decompress(args.input, args.output, progress=_progress("decompress"))
        print("%s: %d frames" % (done["File"], done["Frames"]))
    elif args.command == "info":
        d = animgc.info(args.input)
        print(json.dumps(d, indent=1)) if args.json else _print_info(d)
    elif args.command == "compare":
        metrics = animgc.compare(args.original, args.reconstructed)
        compared = animgc.blocks(args.original)
        if args.json:
            print(json.dumps(dict(metrics, **({"Blocks": compared} if compared else {})), indent=1))
        else:
            if compared:
                print("blocks (measured as one mesh): " + ", ".join(compared))
            _print_figures(metrics)
    elif args.command == "rd":
        methods = [m.strip() for m in args.methods.split(",") if m.strip()]
        rows = animgc.rd_curve(args.input, methods=methods, rates=_numbers(args.rates, "--rates"), png=args.png,
                               workdir=args.workdir, progress=_progress("rd"))
        keys = ["Method", "TargetBitsPerVertexFrame", "GeometryBitsPerVertexFrame", "BitsPerVertexFrame", "KGError",
                "STED", "MaxError"]
        if args.json:
            print(json.dumps(rows, indent=1))
        else:
            _print_table(rows, keys)
        if args.png:
            print("animgc: plot in " + args.png, file=sys.stderr)


def quiet():
    """ParaView's own messages (on file descriptor 2) off: errors come back
    as one line through UserError, on a copy of the original stderr."""
    global ERR
    ERR = open(os.dup(2), "w")
    sys.stderr = ERR
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 2)
    os.close(devnull)


def main(argv=None):
    sys.stdout, sys.stderr = OUT, ERR
    args = parser().parse_args(argv)  # exits 2 on bad arguments; make that 1 below
    if not args.verbose:
        quiet()
    try:
        import animgc_start

        animgc_start.index_proxy_documentation()  # before paraview.simple is imported
        import animgc

        run(args)
        return 0
    except (animgc.UserError, ValueError) as e:
        print("animgc: error: %s" % e, file=ERR)
        return 1
    except Exception as e:  # a bug of ours: say so, with the trace for the report
        import traceback

        traceback.print_exc(file=ERR)
        print("animgc: internal error: %s" % e, file=ERR)
        return 2


if __name__ == "__main__":
    try:
        code = main()
    except SystemExit as e:  # argparse: usage errors are user errors
        code = 1 if e.code == 2 else (e.code or 0)
    OUT.flush()
    ERR.flush()
    if "animgc" in sys.modules:
        sys.modules["animgc"].remove_scratch_directories()
    os._exit(code)
