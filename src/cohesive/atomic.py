"""Atomic file writes, the one helper every writer of the package uses.

:func:`atomic_write` lets a writer fill a new file next to the target and
then renames it over the target, so an interrupted job never leaves a
complete-looking partial file and readers see either the old or the new
file.  The new file gets the mode an ordinary ``open(path, "w")`` would give
it, ``0o666 & ~umask`` (the kernel applies the umask and any default ACL),
not the owner-only 0600 of :func:`tempfile.mkstemp`: on a shared cluster the
group can read the results.

Imports nothing from the package (the lowest layer, tests/test_layers.py).
"""
from __future__ import annotations

import os
import secrets
from pathlib import Path

_TRIES = 100


def _new_file(directory: Path, name: str) -> Path:
    """Create an empty, new file ``.tmp-<name>-<random>`` in ``directory``, mode 0o666 minus the umask."""
    for _ in range(_TRIES):
        tmp = directory / f".tmp-{name}-{secrets.token_hex(6)}"
        try:
            fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return tmp
    raise FileExistsError(f"no free temporary name for {name!r} in {directory} after {_TRIES} tries")


def atomic_write(path, writer) -> None:
    """Call ``writer(tmp_path)`` and rename the result onto ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        Target file; its directory is created if missing.
    writer : callable
        ``writer(tmp)`` writes the whole content to the path ``tmp`` (a ``str``,
        an existing empty file in the target's directory).  If it raises, the
        temporary file is removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _new_file(path.parent, path.name)
    try:
        writer(str(tmp))
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    atomic_write(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def strict_json(obj):
    """A copy of ``obj`` (dicts, lists, tuples, scalars; numpy scalars too) with every non-finite float as ``None``.

    ``json.dumps(strict_json(obj), allow_nan=False)`` then writes strict (RFC 8259) JSON:
    Python's default writes NaN/Infinity, which other parsers reject.
    """
    import math

    if isinstance(obj, dict):
        return {k: strict_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [strict_json(v) for v in obj]
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if hasattr(obj, "item") and not hasattr(obj, "__len__"):  # a numpy scalar
        obj = obj.item()
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    return obj


def write_json(path, obj, **dumps) -> None:
    """Write ``obj`` as strict JSON (non-finite numbers as ``null``) to ``path`` atomically."""
    import json

    write_text(path, json.dumps(strict_json(obj), allow_nan=False, **dumps))


def write_table(df, path) -> None:
    """Write a :class:`pandas.DataFrame` as parquet or CSV (by the suffix of ``path``), atomically.

    CSV floats carry 10 significant digits; the index is not written.
    """
    path = Path(path)
    if path.suffix == ".parquet":
        atomic_write(path, lambda t: df.to_parquet(t, index=False))
    elif path.suffix == ".csv":
        atomic_write(path, lambda t: df.to_csv(t, index=False, float_format="%.10g"))
    else:
        raise ValueError(f"{path}: unknown table format {path.suffix!r}; allowed: .parquet, .csv")
