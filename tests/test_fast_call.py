"""``control.fast_call``: the entry point of a kernel's only compiled version, else the
dispatcher."""

from __future__ import annotations

import numpy as np
from numba import njit

from flexbiped.control.fast_call import single_entry_point


def test_single_version_gives_its_entry_point_with_the_same_result():
    @njit
    def k(a, x):
        a[0] += x
        return a[0]

    assert single_entry_point(k) is k  # nothing compiled yet
    a = np.zeros(2)
    k(a, 1.5)
    fast = single_entry_point(k)
    assert fast is not k
    assert fast(a, 2.0) == 3.5 and a[0] == 3.5


def test_two_versions_keep_the_dispatcher():
    @njit
    def k(a):
        return a.sum()

    k(np.zeros(2))
    k(np.zeros(2, dtype=np.int64))
    assert single_entry_point(k) is k
    assert single_entry_point(len) is len  # not a kernel at all
