"""Calling a compiled (numba) kernel at 1 kHz without the dispatcher's type resolution.

A numba dispatcher resolves the types of every argument on every call to pick the compiled
version: ≈ 0.5–1 µs for the whole-body step's 30 arguments (measured on a recorded walk's
arguments: 5.1 → 4.5 µs per call; issue 14: controller step median ≤ 25 µs). Once the
kernel has exactly one compiled version in this process (the one the caller's warm-up
loaded, and seen again on a real period), that version's entry point takes the same
arguments and runs the same machine code: :func:`single_entry_point` returns it. With more
than one version (someone called the kernel with other argument types) it returns the
dispatcher itself, which stays correct.

Only for arguments whose types the caller owns: the entry point does not check dtypes,
strides or dimensions (an int64 or a strided array would be read as the compiled float64
layout), so a kernel fed a robot driver's arrays keeps the dispatcher (the fusion's
Measurement readings) or copies them into its own buffer first (``Controller.step``: the
encoder angles). Checking the driver's four arrays in Python instead (dtype, ndim and
contiguity each) costs more than it saves: measured 0.49 µs against the dispatcher's
0.37 µs for ``fusion_step``'s 16 arguments.
"""

from __future__ import annotations

from collections.abc import Callable


def single_entry_point(kernel) -> Callable:
    """The entry point of ``kernel``'s only compiled version, or ``kernel`` (module note)."""
    sigs = getattr(kernel, "signatures", None)
    if not sigs or len(sigs) != 1:
        return kernel
    return kernel.overloads[sigs[0]].entry_point
