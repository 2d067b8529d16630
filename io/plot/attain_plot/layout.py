"""A group's attributes read through the layout the file carries (docs/results.md,
"Attribute layouts").

Every attain group with attributes has an `attributes` table (a compound dataset: name,
type, width, description) listing every attribute the group may carry, conditional ones
included. Attributes(group) reads by those names: asking for one the layout does not list
is this package's mistake (a misspelt or retired name), and raises LayoutError instead of
quietly giving the default. An attribute the layout lists but the group does not carry
(a conditional one) gives the default. Objects without a table (datasets, pyPESTO's
groups, files written before the layouts) are read by name: legacy.py says what else
differs for those files.
"""

import h5py
import numpy as np

from .values import floats, text, texts


class LayoutError(KeyError):
    """A read of an attribute that the group's layout does not list."""


def layout_table(obj):
    """{name: type} of obj's `attributes` table, or None when it has none (or not one
    with at least the fields name and type)."""
    if not isinstance(obj, (h5py.Group, h5py.File)):
        return None
    table = obj.get("attributes")
    if not isinstance(table, h5py.Dataset) or table.dtype.names is None:
        return None
    if not all(k in table.dtype.names for k in ("name", "type")):
        return None
    return {text(e["name"]): text(e["type"]) for e in np.atleast_1d(table[()])}


class Attributes:
    """The attributes of an HDF5 group (or dataset), by the names its layout lists."""

    def __init__(self, obj):
        self._obj = obj
        self._attrs = obj.attrs if obj is not None else {}
        self.layout = layout_table(obj)

    def _check(self, name):
        if self.layout is not None and name not in self.layout:
            raise LayoutError("%s: the file's layout lists no attribute '%s' (it lists: %s)" % (
                self._obj.name, name, ", ".join(sorted(self.layout))))

    def has(self, name):
        """Whether the group carries `name` (a name of its layout)."""
        self._check(name)
        return name in self._attrs

    def get(self, name, default=None):
        """The raw value as h5py reads it, or default."""
        self._check(name)
        return self._attrs[name] if name in self._attrs else default

    def number(self, name, default=float("nan")):
        """A numeric attribute's (first) value as float, or default."""
        value = self.get(name)
        if value is None:
            return default
        try:
            return float(np.asarray(value).ravel()[0])
        except (TypeError, ValueError, IndexError):
            return default

    def integer(self, name, default=-1):
        """A numeric attribute as int (default when missing or not finite)."""
        v = self.number(name)
        return int(v) if np.isfinite(v) else default

    def text(self, name, default=""):
        value = self.get(name)
        return text(value) if value is not None else default

    def texts(self, name, count, default):
        """A string-array attribute as `count` str, padded with default(i)."""
        return texts(self.get(name), count, default)

    def floats(self, name, count):
        """A numeric-array attribute as `count` floats, NaN-padded."""
        return floats(self.get(name), count)

    def count(self, name):
        """How many values the attribute holds (0 when missing)."""
        value = self.get(name)
        return 0 if value is None else len(np.atleast_1d(value))


def enumeration(group, name):
    """The names of the file's /enumerations/<name> by code, or None (older files)."""
    e = group.file.get("/enumerations/" + name)
    return [text(v) for v in e[()]] if isinstance(e, h5py.Dataset) else None
