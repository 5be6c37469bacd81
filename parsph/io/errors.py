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


METADATA = 64 * 1024  # bytes: HDF5's superblock, object headers and B-trees of an output


def os_reason(path, offset):
    """Why the operating system refuses to write `path` up to byte `offset`: HDF5's MPI-IO
    layer reports only "file write failed". A file system without room for the bytes still
    missing (offset less what the file holds, plus METADATA for HDF5's own) is a full disk;
    otherwise the failed write is asked again with one byte at the end (the file is a
    temporary or an output about to be discarded), which a file-size limit refuses. None
    when neither refuses. The free-space check comes first because a full disk may still
    have a few blocks left after the failed write, where the one-byte probe would succeed."""
    try:
        fd = os.open(path, os.O_WRONLY)
    except OSError as e:
        return e.strerror
    try:
        held = os.fstat(fd).st_blocks * 512
        fs = os.fstatvfs(fd)
        if fs.f_bavail * fs.f_frsize < int(offset) - held + METADATA:
            return os.strerror(errno.ENOSPC)
        os.pwrite(fd, b"\0", max(0, int(offset)))
    except OSError as e:
        return e.strerror
    finally:
        os.close(fd)
    return None
