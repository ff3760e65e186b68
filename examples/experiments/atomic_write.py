#!/usr/bin/env python3
"""Replaces a file atomically, as every Hion tool writes one (hion::model::WriteFileAtomically).

    python3 atomic_write.py PATH < CONTENTS      (for shell scripts: run-all.sh)
    from atomic_write import write_atomically    (plot.py)

The contents go to a temporary file created exclusively in PATH's directory (O_CREAT | O_EXCL |
O_NOFOLLOW: nothing planted under its name, not even a link, is opened; the next name is tried),
are synced, and the temporary file is renamed over PATH, so readers see the old file or the
whole new one and a link planted at PATH is replaced, never followed. The new file's mode is
0666 minus the umask, or the mode of the file it replaces when that is a regular file of this
user's (lstat, st_uid == euid): another user's file planted at PATH lends neither its mode nor
its owner. PATH must not be a directory, device, FIFO or socket. On failure nothing is left
behind and PATH is untouched.
"""
import errno
import os
import stat
import sys


def _refusal(path):
    """Why PATH cannot be replaced by a file (errno, text), or None."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    except OSError as e:
        return e.errno, e.strerror
    if stat.S_ISDIR(st.st_mode):
        return errno.EISDIR, "is a directory"
    if not stat.S_ISREG(st.st_mode):
        return errno.EINVAL, "not a regular file (a device, FIFO or socket is never replaced)"
    return None


def write_atomically(path, data):
    """Replaces PATH (str or bytes) by DATA (bytes). Raises OSError (strerror: what went wrong,
    filename: PATH) on failure."""
    if "\0" in os.fsdecode(path):
        raise OSError(errno.EINVAL, "a path with a NUL byte names no file", path)
    problem = _refusal(path)
    if problem:
        raise OSError(problem[0], problem[1], path)
    directory, base = os.path.split(path)
    if os.fsdecode(base) in ("", ".", ".."):
        raise OSError(errno.EINVAL, "not a file name", path)
    sep = b"/" if isinstance(path, bytes) else "/"
    prefix = directory + sep if directory else directory
    fd, temp = -1, None
    for n in range(100):
        name = f".{os.fsdecode(base)}.tmp-{os.getpid()}-{n}"
        temp = prefix + (os.fsencode(name) if isinstance(path, bytes) else name)
        try:
            fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC,
                         0o666)
            break
        except FileExistsError:
            continue
        except OSError as e:
            raise OSError(e.errno, f"cannot create a temporary file in {os.fsdecode(directory or '.')}: "
                          f"{e.strerror}", path) from None
    if fd < 0:
        raise OSError(errno.EEXIST, "no free temporary name in its directory", path)
    try:
        try:
            old = os.lstat(path)
            if stat.S_ISREG(old.st_mode) and old.st_uid == os.geteuid():
                os.fchmod(fd, stat.S_IMODE(old.st_mode) & 0o777)
        except FileNotFoundError:
            pass
        view = memoryview(data)
        while view:
            written = os.write(fd, view)
            view = view[written:]
        os.fsync(fd)
        os.close(fd)
        fd = -1
        os.rename(temp, path)
    except BaseException:
        if fd >= 0:
            os.close(fd)
        try:
            os.unlink(temp)
        except OSError:
            pass
        raise
    try:  # makes the rename durable; best effort, as some file systems cannot sync a directory
        dfd = os.open(directory or ".", os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: atomic_write.py PATH < CONTENTS")
    path = os.fsencode(sys.argv[1])
    try:
        write_atomically(path, sys.stdin.buffer.read())
    except OSError as e:
        sys.exit(f"atomic_write.py: {os.fsdecode(path)}: {e.strerror}")


if __name__ == "__main__":
    main()
