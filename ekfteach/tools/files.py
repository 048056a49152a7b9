"""Never lose a user's file: write beside the target under a temporary name, then replace it.

Used by every command that writes files (``figures``, ``grade --csv/--plot``, ``student-edition``)
and by the benchmark. Standard library only, so the command line stays fast to start.
"""
import os


def open_temporary(path):
    """A new, exclusive temporary file beside ``path``: ``(temporary path, file descriptor)``.

    ``O_EXCL`` means it can never be someone else's file of the same name; the name carries the
    process id and random bytes, so concurrent runs into one folder do not collide.
    """
    folder = os.path.dirname(os.path.abspath(path))
    tmp = os.path.join(folder, f".{os.path.basename(path)}.{os.getpid()}.{os.urandom(4).hex()}.tmp")
    return tmp, os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)


def replace_all(files, progress=None):
    """Write each ``(path, data)`` (bytes) beside its target under a temporary name, then rename each into place.

    Nothing is renamed before every file is written in full, so a full disk or a Ctrl-C while
    writing leaves every target as it was; one during the renames leaves each target either old or
    complete. On any failure the temporary files not yet renamed are removed and the exception
    propagates. ``progress`` (a dict), if given, holds ``path``, the file being written or renamed,
    and ``replaced``, how many targets are already new: what the caller's message needs.
    """
    progress = {} if progress is None else progress
    progress.update(path=None, replaced=0)
    temps = []
    try:
        for path, data in files:
            progress["path"] = path
            tmp, fd = open_temporary(path)
            temps.append(tmp)
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
        for (path, _), tmp in zip(files, temps):
            progress["path"] = path
            os.replace(tmp, path)
            progress["replaced"] += 1
    except BaseException:
        for tmp in temps[progress["replaced"]:]:
            try:
                os.remove(tmp)
            except OSError:
                pass
        raise


def write_atomic(path, data):
    """Write ``data`` (bytes) to ``path`` through a temporary file in the same folder (:func:`replace_all`).

    ``path`` is either the old file or the complete new one, never a partial file; on any failure
    (Ctrl-C included) only the temporary file is removed.
    """
    replace_all([(path, data)])
