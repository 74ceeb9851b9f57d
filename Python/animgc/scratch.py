"""Temporary directories that go away with the process."""

_scratch_directories = []


def scratch_directory(prefix="animgc-"):
    """A new temporary directory, removed with its files when the Python
    process exits: the readers opened on its files may be used until then."""
    import atexit
    import tempfile

    if not _scratch_directories:
        atexit.register(remove_scratch_directories)
    path = tempfile.mkdtemp(prefix=prefix)
    _scratch_directories.append(path)
    return path


def remove_scratch_directories():
    """Removes the directories scratch_directory made (for a process that
    leaves through os._exit, which skips atexit)."""
    import shutil

    while _scratch_directories:
        shutil.rmtree(_scratch_directories.pop(), ignore_errors=True)
