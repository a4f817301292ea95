"""The output of a transect run as plain arrays: what its :class:`xarray.Dataset` is made of.

:func:`canopy.transect.run` returns the Dataset (``fields.to_xarray()``). The command line asks
for the fields themselves and writes them straight to netCDF (:meth:`RunFields.to_netcdf`),
because importing xarray and pandas is a third of its start-up and a run of a flume scene
takes milliseconds (docs/cli.md, "Start-up"). The file is the one ``Dataset.to_netcdf`` with
:func:`blade.io.netcdf_encoding` writes: the same variables, dimensions, attributes and
``_FillValue`` s (tests/canopy/test_fields.py opens both with xarray and compares them).

:class:`RunFields` reads like the parts of a Dataset that :mod:`canopy.summary` and
:mod:`canopy.interop` use: ``fields[name].values`` / ``.attrs`` / ``.dims``, ``name in fields``,
``fields.data_vars`` (names) and ``fields.attrs``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Field", "RunFields"]


@dataclass
class Field:
    """One variable: dimension names, values (numpy) and attributes."""

    dims: tuple
    values: np.ndarray
    attrs: dict = field(default_factory=dict)


class RunFields:
    """Coordinates and data variables (name -> ``(dims, values, attrs)``) and global attributes
    of a run's output, in their order."""

    def __init__(self, coords, data, attrs=None):
        def field_of(dims, values, attrs):
            return Field((dims,) if isinstance(dims, str) else tuple(dims), np.asarray(values),
                         dict(attrs))

        self.coords = {k: field_of(*v) for k, v in coords.items()}
        self.data = {k: field_of(*v) for k, v in data.items()}
        self.attrs = dict(attrs or {})

    @property
    def data_vars(self):
        return list(self.data)

    def __contains__(self, name):
        return name in self.data or name in self.coords

    def __getitem__(self, name):
        if name in self.data:
            return self.data[name]
        return self.coords[name]

    def to_xarray(self):
        """The :class:`xarray.Dataset` of these fields."""
        import xarray as xr

        def parts(fields):
            return {k: (f.dims, f.values, dict(f.attrs)) for k, f in fields.items()}

        return xr.Dataset(parts(self.data), coords=parts(self.coords), attrs=dict(self.attrs))

    def to_netcdf(self, path):
        """Write netCDF4 (HDF5, through h5netcdf) atomically (:func:`blade.io.atomic_path`);
        returns the path. As xarray writes them: float data variables have ``_FillValue`` NaN,
        coordinates none (CF: coordinate values are never missing)."""
        import h5netcdf

        from blade.io import atomic_path

        sizes = {}
        for name, f in {**self.coords, **self.data}.items():
            for dim, n in zip(f.dims, f.values.shape):
                if sizes.setdefault(dim, n) != n:
                    raise ValueError(f"{name}: dimension {dim} has length {n}, elsewhere "
                                     f"{sizes[dim]}")
        with atomic_path(path, ".nc.tmp") as tmp:
            with h5netcdf.File(tmp, "w") as nc:
                nc.dimensions = sizes
                for name, f in self.coords.items():
                    _variable(nc, name, f, fill=False)
                for name, f in self.data.items():
                    _variable(nc, name, f, fill=f.values.dtype.kind == "f")
                for k, v in self.attrs.items():
                    nc.attrs[k] = _attribute(v)
        return path


def _variable(nc, name, f, fill):
    v = nc.create_variable(name, f.dims, f.values.dtype,
                           fillvalue=np.nan if fill else None)
    v[...] = f.values
    for k, a in f.attrs.items():
        v.attrs[k] = _attribute(a)


def _attribute(value):
    # numbers as 1-element arrays and text as str, as xarray hands them to h5netcdf
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"attribute value {value!r}: netCDF has no booleans")
    return np.atleast_1d(np.asarray(value))
