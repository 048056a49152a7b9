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


def write_atomic(path, data):
    """Write ``data`` (bytes) to ``path`` through a temporary file in the same folder.

    ``path`` is either the old file or the complete new one, never a partial file; on any failure
    (Ctrl-C included) only the temporary file is removed.
    """
    tmp, fd = open_temporary(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
