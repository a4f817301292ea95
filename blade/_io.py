"""Atomic file writes: render to a temporary file beside the target, then rename, so a crash or
an error never leaves a partial file under the target's name."""
from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path, suffix=".tmp"):
    """Yield a temporary path next to ``path``; on success it replaces ``path``, on error it is
    removed. The file gets the permissions of a normally created one (mkstemp makes it 0600)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                               prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_netcdf(ds, path):
    """Write an ``xarray.Dataset`` to netCDF (h5netcdf) atomically."""
    with atomic_path(path, ".nc.tmp") as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")


def write_text(path, text):
    """Write text atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
