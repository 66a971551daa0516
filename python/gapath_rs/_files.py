"""Reading input files within bounds: regular files only (a FIFO or a device would block or never
end), at most MAX_FILE_BYTES, and images of at most MAX_PIXELS cells."""

from __future__ import annotations

import os
import stat

#: The largest input file read (bytes): far above any map or scenario in use, far below memory.
MAX_FILE_BYTES = 256 * 2**20
#: The most cells of an occupancy image (a 8192 x 8192 map); 2000 x 2000 is 4 million.
MAX_PIXELS = 2**26


def read_bytes(path: str) -> bytes:
    """The contents of the regular file ``path``; ValueError naming it when it is not a regular file,
    cannot be read, or is larger than MAX_FILE_BYTES."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror or e}") from None
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{path}: not a regular file (a FIFO, device or directory is refused)")
    if st.st_size > MAX_FILE_BYTES:
        raise ValueError(f"{path}: {st.st_size} bytes, above the {MAX_FILE_BYTES} read at most")
    try:
        with open(path, "rb") as f:
            return f.read(MAX_FILE_BYTES + 1)[:MAX_FILE_BYTES]
    except OSError as e:
        raise ValueError(f"{path}: cannot read: {e.strerror or e}") from None


def read_text(path: str, encoding: str = "utf-8", errors: str = "strict") -> str:
    """``read_bytes`` decoded; ValueError naming the file when it is not valid text."""
    try:
        return read_bytes(path).decode(encoding, errors)
    except UnicodeDecodeError as e:
        raise ValueError(f"{path}: not {encoding} text (byte {e.start})") from None


def check_pixels(path: str, rows: int, cols: int) -> None:
    """ValueError when a rows x cols image is above MAX_PIXELS (checked before it is allocated)."""
    if rows * cols > MAX_PIXELS:
        raise ValueError(
            f"{path}: {cols} x {rows} = {rows * cols} cells, above the {MAX_PIXELS} a map may have"
        )
