"""Writing a file so that a reader sees the old one or the new one, never half of either: the
content goes to a temporary file beside it, which then replaces it in one rename. Every output
of the Python side (checkpoints, exported models, reports, figures, fixtures) is written here, and
a failure at any step removes the temporary file and leaves the old file as it was."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path


def atomic_write(path: Path, content: bytes | str | Callable[[Path], None]) -> None:
    """`content` as bytes or text, or a function that writes the temporary file it is given (which
    keeps `path`'s suffix, for writers that choose a format by it)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}{path.suffix}")
    try:
        if isinstance(content, bytes):
            tmp.write_bytes(content)
        elif isinstance(content, str):
            tmp.write_text(content)
        else:
            content(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
