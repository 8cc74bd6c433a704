"""Keep the memory of freed numpy arrays in the process instead of handing it back to the OS.

A bounce of a 65 536-sample wavefront creates and frees about a hundred temporary arrays of
0.25–0.8 MB. glibc's allocator returns freed memory at the top of its heap to the kernel as soon
as more than twice the last large block is free there (its "trim threshold"), so the next
temporaries touch fresh pages and every page faults in again: about 17 000 page faults per two
wavefronts on the Cornell box, a tenth of the render's CPU time spent zeroing pages in the
kernel. Raising the trim threshold keeps that memory mapped for the next bounce; blocks above
the mmap threshold (huge scene tables) still get their own mapping and go back when freed.

This changes where numpy's buffers live, never a number in them: images are the same bit for
bit. On a C library without `mallopt` (macOS, musl) or without a C library that ctypes can open
by name (Windows, where `CDLL(None)` is a TypeError) it does nothing.
"""
from __future__ import annotations

import ctypes

#: glibc's mallopt parameters (malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
#: free memory the heap may keep at its top before returning it to the OS
TRIM_THRESHOLD = 256 << 20
#: blocks at least this large get their own mapping (glibc's own upper limit for it: 32 MiB)
MMAP_THRESHOLD = 32 << 20

_done = False


def keep_freed_memory() -> bool:
    """Set the allocator's thresholds once per process (every worker calls it before its first
    chunk). Returns True when the C library took them."""
    global _done
    if _done:
        return True
    try:
        # the process's own symbols, where the C library's mallopt is (no ctypes.util: it
        # imports shutil, subprocess and tempfile, a tenth of a second at start-up)
        libc = ctypes.CDLL(None)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):
        # no C library to open, or one without mallopt: keep the allocator's defaults
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    ok = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    _done = ok
    return ok
