"""The box the stabilizer's ZMP must stay in: the support soles as the controller knows them.

The soles are axis-aligned rectangles (the gaits do not yaw) around each sole point (below the
ankle): x from −heel_length to foot_length − heel_length, y ±foot_width/2 (the robot's design
data). In double support the box spans both soles: the axis-aligned box of the two rectangles.
It is larger than their convex hull near two of its corners (an approximation on the safe
side only while the feet are side by side; the margin covers the rest for the gaits here).
"""

from __future__ import annotations


def support_box(soles: list[tuple[float, float]], heel: float, toe: float, half_width: float,
                margin: float) -> tuple[float, float, float, float]:
    """(x_lo, x_hi, y_lo, y_hi) [m] of the soles at ``soles`` [(x, y)], shrunk by ``margin``.

    Args:
        soles: sole points (x, y) [m] of the feet on the floor (one or two).
        heel: distance sole point → heel [m] (> 0). toe: sole point → toe [m].
        half_width: half the sole width [m]. margin: [m].
    """
    xs = [x for x, _ in soles]
    ys = [y for _, y in soles]
    return (min(xs) - heel + margin, max(xs) + toe - margin,
            min(ys) - half_width + margin, max(ys) + half_width - margin)
