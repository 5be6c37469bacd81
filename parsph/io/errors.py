"""The error of an output that could not be written (a full disk, a file-size limit, a
file system that refuses a lock): it names the file and the reason."""

import errno
import os
import re


class OutputError(RuntimeError):
    """A file could not be written; the message says which and why."""


def reason(exc):
    """The operating system's reason inside an OSError, also when HDF5 wraps it in its
    error stack ("errno = 27, error message = 'File too large'")."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    text = str(exc)
    found = re.search(r"error message = '([^']+)'", text)
    if found:
        return found.group(1)
    found = re.search(r"errno = (\d+)", text)
    if found:
        code = int(found.group(1))
        return f"{errno.errorcode.get(code, code)}: {os.strerror(code)}"
    return text


def os_reason(path, offset):
    """Why the operating system refuses to write `path` at byte `offset`: HDF5's MPI-IO
    layer reports only "file write failed", so a failed write is asked again with one byte
    (the file is a temporary or an output about to be discarded). None when it succeeds."""
    try:
        fd = os.open(path, os.O_WRONLY)
    except OSError as e:
        return e.strerror
    try:
        os.pwrite(fd, b"\0", max(0, int(offset)))
    except OSError as e:
        return e.strerror
    finally:
        os.close(fd)
    return None
