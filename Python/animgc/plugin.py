"""Finding and loading the built AnimGC plugin."""
import os

from paraview import servermanager, simple

from .errors import UserError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _plugin_path():
    candidates = [os.environ.get("ANIMGC_PLUGIN", ""),
                  os.path.join(ROOT, "build", "lib", "paraview-plugins", "AnimGC", "AnimGC.so")]
    for path in candidates:
        if path and os.path.exists(path):
            return path
    raise UserError("the AnimGC plugin is not built: run scripts/build.sh, or set ANIMGC_PLUGIN to AnimGC.so")


def load_plugin():
    """Loads the AnimGC plugin unless its proxies are already known."""
    if servermanager.ProxyManager().GetPrototypeProxy("filters", "AnimationCompression") is None:
        simple.LoadPlugin(_plugin_path(), remote=False, ns=None)
    return True
