"""The base-2 (0, 2)-sequence the low-discrepancy samplers share: van der Corput and Sobol's
second dimension, as 32-bit fixed-point numbers.

Both are linear over the bits of the index i: coordinate = XOR of the generator columns of i's set
bits. Van der Corput's columns are 2^(31−b) (the bit reversal of i); Sobol's second dimension has
c_0 = 2^31, c_b = c_(b−1) XOR (c_(b−1) >> 1). Together their first 2^k points form a (0, k, 2)-net:
every dyadic box of area 2^−k holds one point.
"""
from __future__ import annotations

import numpy as np

from .hashing import U32, reverse_bits


def van_der_corput(i: np.ndarray) -> np.ndarray:
    """(m,) uint32: the base-2 radical inverse of i as a fixed-point fraction of 2^32."""
    return reverse_bits(np.asarray(i, U32))


def sobol_second(i: np.ndarray) -> np.ndarray:
    """(m,) uint32: Sobol's second dimension at indices i, a fixed-point fraction of 2^32."""
    i = np.asarray(i, U32)
    out = np.zeros(i.shape, U32)
    v = 1 << 31
    for b in range(32):
        bit = (i >> U32(b)) & U32(1)
        if not bit.any():
            if not (i >> U32(b)).any():
                break
        out ^= bit * U32(v)
        v ^= v >> 1
    return out
