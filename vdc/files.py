"""Files written whole or not at all: through a temporary file in the same folder, renamed.

An interrupted write (Ctrl-C, a full disk, a killed process) leaves the old file, or none,
never a half-written one under the final name, which a later run would take as current.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["replacing", "write_atomically"]


@contextmanager
def replacing(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path`` (same suffix) to write to; renamed to ``path`` when
    the block ends without an error, removed when it raises.

    Parameters
    ----------
    path : str or path
        The file to write.
    """
    target = Path(path)
    handle, temporary = tempfile.mkstemp(dir=target.parent, prefix=f".{target.stem}.",
                                         suffix=target.suffix)
    os.close(handle)
    try:
        yield Path(temporary)
        os.chmod(temporary, 0o666 & ~_umask())  # mkstemp makes it private; keep the usual mode
        os.replace(temporary, target)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_atomically(path: str | Path, text: str | bytes) -> Path:
    """Write ``text`` (or bytes) to ``path`` whole or not at all (:func:`replacing`).

    Parameters
    ----------
    path : str or path
        The file.
    text : str or bytes
        Its content.
    """
    with replacing(path) as temporary:
        if isinstance(text, bytes):
            temporary.write_bytes(text)
        else:
            temporary.write_text(text, encoding="utf-8")
    return Path(path)


def _umask() -> int:
    current = os.umask(0)
    os.umask(current)
    return current
