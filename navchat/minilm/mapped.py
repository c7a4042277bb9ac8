"""A ``.safetensors`` file's tensors as read-only numpy views of the memory-mapped file.

``safetensors.numpy.load_file`` copies every tensor into memory: MiniLM's 91 MB,
0.08 s of every fresh process that reads a command. A command embeds a few
word pieces, so of the word-embedding table (47 MB of the 91) it reads a few
rows; mapped, the rest of the file is never read. The values are the file's
bytes either way (the format is little-endian, its header JSON:
https://github.com/huggingface/safetensors#format).
"""

from __future__ import annotations

import json
import math
import mmap
import os
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["map_safetensors"]

_DTYPES = {"F64": "<f8", "F32": "<f4", "F16": "<f2", "I64": "<i8", "I32": "<i4", "I16": "<i2",
           "I8": "i1", "U8": "u1", "BOOL": "?"}  # fmt: skip
_MAX_HEADER = 100_000_000  # the format's own limit


def map_safetensors(path: str | os.PathLike[str]) -> dict[str, np.ndarray[Any, Any]]:
    """The tensors of ``path``, each a read-only array over the mapped file.

    Raises
    ------
    OSError
        When the file cannot be read.
    ValueError
        When it is not a safetensors file, or holds a dtype numpy has no exact match for.
    """
    with open(Path(path), "rb") as fh:
        size = os.fstat(fh.fileno()).st_size
        head = fh.read(8)
        n = int.from_bytes(head, "little")
        if len(head) < 8 or n > min(size - 8, _MAX_HEADER):
            msg = f"{path} is not a safetensors file (header length {n})"
            raise ValueError(msg)
        header = json.loads(fh.read(n))
        buf = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
    base = 8 + n
    tensors: dict[str, np.ndarray[Any, Any]] = {}
    for name, info in header.items():
        if name == "__metadata__":
            continue
        if info["dtype"] not in _DTYPES:
            msg = f"{path}: tensor {name} has dtype {info['dtype']}, which is not read here"
            raise ValueError(msg)
        dtype = np.dtype(_DTYPES[info["dtype"]])
        start, end = (int(x) for x in info["data_offsets"])
        shape = tuple(int(x) for x in info["shape"])
        count = math.prod(shape)
        if end - start != count * dtype.itemsize or start < 0 or base + end > size:
            msg = f"{path}: tensor {name} does not fit the file"
            raise ValueError(msg)
        array = np.frombuffer(buf, dtype=dtype, count=count, offset=base + start)
        tensors[name] = array.reshape(shape)
    return tensors
