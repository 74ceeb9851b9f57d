"""How the package reports problems: UserError for what the user can fix,
and the VTK errors a pipeline raised, collected while it runs."""
import re


class UserError(Exception):
    """A problem with the input or the arguments, stated in one line."""


class VTKErrors:
    """Collects the VTK errors raised while a pipeline runs."""

    def __init__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        self.window = vtkOutputWindow.GetInstance()
        self.messages = []

    def __enter__(self):
        def keep(_obj, _event, text=None):
            self.messages.append(text or "")
        keep.CallDataType = "string0"
        self.tag = self.window.AddObserver("ErrorEvent", keep)
        return self

    def __exit__(self, *exc):
        self.window.RemoveObserver(self.tag)
        return False

    def first(self):
        """The first error's message, without VTK's location prefix."""
        for text in self.messages:
            lines = [l for l in text.splitlines() if l.strip() and not l.startswith("ERROR: In ")]
            if lines:
                return re.sub(r"^\w+ \(0x[0-9a-f]+\): ", "", lines[0].strip())
        return ""
