"""Issue 15's cadence × step-length grid: 10-step walks at step periods 0.6–1.2 s (single
support 2/3, double support 1/3 of it) and the 0.6 s + 0.2 s gait, step lengths 0.10–0.35 m;
per cell: fell, steps completed, travel / plan, Δx_g band RMS. Two processes at most.

    PYTHONPATH=. python examples/cadence_grid.py gravity-aware '{"balance.dcm_feedback": true}' \
        out.json [PERIODS [LENGTHS]]

The overrides are dotted ``Config`` keys (``params.with_overrides``), over the defaults or over
a preset given as ``"config": FILE`` (e.g. ``'{"config":
"examples/configs/agile_walking.toml"}'``); PERIODS (optional, e.g.
``1.2,0.8``; ``all``: every one) keeps only those step periods (0.8 is the 0.6 s + 0.2 s
gait); LENGTHS (optional, e.g. ``0.35``) only those step lengths.

Measured 2026-12-15 (gravity-aware, 10 steps, stabilizer
off, ``sim.sensor_delay`` set to 0.001 s unless said). Per cell: ``ok`` (no fall) or ``F<n>``
(fell, n steps completed), travel / plan, Δx_g band RMS [mm]. Columns: ``default``;
``stiff``: ``gait.stiff_walking_double_support``
(the front foot keeps K_fp in the walking double supports, compliant only in the final one);
``+close``: and ``gait.closing_step``; ``lean DS``: ``gait.landing_lean = "double_support"``;
``load``: ``gait.double_support_load`` (the front foot's height follows the plan's share of the
weight, ``FrontFoot.load_dz``); ``load+stiff``; ``best``: load + stiff + closing step; ``best 0
ms``: the same at zero delay. ``*``: measured before the push-table stabilizer changes and
the turning plans (the default column was 3 both before and after, load + stiff + close 13
before).

    Ts + Td       L     default      stiff*       +close*      lean DS*
    0.4+0.2       0.10  F4 -.16 4.3  F5 -.04 3.8  F5 -.01 5.3  F10 .95 4.2
    0.4+0.2       0.20  F4 .44 4.0   F4 .40 4.9   F4 .41 4.8   F5 .02 5.0
    0.4+0.2       0.25  F3 .38 4.0   F4 .32 4.2   F4 .34 4.2   F4 .11 3.3
    0.4+0.2       0.30  F3 .28 3.2   F3 .29 4.3   F3 .28 4.0   F3 .16 4.8
    0.4+0.2       0.35  F3 .59 4.2   F3 .17 4.3   F3 .51 4.2   F3 .44 3.8
    0.533+0.267   0.10  F5 -.09 8.7  F4 .52 4.5   F4 .53 4.6   F7 .09 5.8
    0.533+0.267   0.20  F3 .49 5.7   F4 .59 5.7   F4 .62 5.7   F5 .23 7.1
    0.533+0.267   0.25  F3 .41 6.8   F4 .56 7.7   F4 .60 8.8   F5 .50 7.4
    0.533+0.267   0.30  F3 .40 6.9   F4 .56 10.1  F4 .56 10.3  F5 .48 7.3
    0.533+0.267   0.35  F3 .30 15.3  F4 .45 10.1  F4 .48 10.0  F5 .48 10.5
    0.667+0.333   0.10  F4 .97 3.6   ok .96 2.2   ok .96 2.1   ok .94 4.2
    0.667+0.333   0.20  F3 .38 3.2   ok .97 3.7   ok .97 3.8   ok 1.02 4.8
    0.667+0.333   0.25  F3 .35 3.8   ok .97 5.0   ok .97 5.0   ok .95 5.4
    0.667+0.333   0.30  F4 .52 6.8   F10 .87 5.8  ok .98 5.9   F10 .79 6.1
    0.667+0.333   0.35  F10 .88 7.6  F10 .88 7.4  ok .97 7.9   F6 .58 7.4
    0.8+0.4       0.10  ok .97 3.2   ok .98 3.2   ok .98 3.1   ok .97 5.0
    0.8+0.4       0.20  ok .97 3.6   ok .99 3.3   ok .99 3.3   ok .98 5.0
    0.8+0.4       0.25  ok .98 4.9   ok .99 4.9   ok .99 4.7   ok .98 4.9
    0.8+0.4       0.30  F10 .87 6.2  F10 .88 6.0  ok .99 5.9   ok .98 5.2
    0.8+0.4       0.35  F4 .31 5.7   F4 .30 4.5   F4 .31 4.2   F3 .22 4.6
    0.6+0.2       0.10  F8 .74 6.8   F3 .37 4.2   F3 .39 4.2   ok .94 2.9
    0.6+0.2       0.20  F3 .39 5.3   F4 .64 7.2   F4 .66 7.2   F5 .25 5.5
    0.6+0.2       0.25  F3 .32 6.4   F4 .47 8.5   F4 .51 8.4   F4 .57 5.6
    0.6+0.2       0.30  F3 .32 7.5   F4 .38 7.5   F4 .40 7.4   F5 .48 7.6
    0.6+0.2       0.35  F3 .26 7.9   F4 .35 7.8   F4 .35 7.9   F4 .41 7.4
    cells that walk         3            6            9            8

    Ts + Td       L     load*        load+stiff   best         best 0 ms
    0.4+0.2       0.10  F5 .03 3.1   ok .87 1.6   ok .88 1.6   ok .93 1.0
    0.4+0.2       0.20  F4 .48 3.9   F7 .76 4.5   F7 .66 6.2   F6 .73 2.9
    0.4+0.2       0.25  F4 .31 4.7   F5 .44 4.3   F5 .39 3.6   F5 .52 4.1
    0.4+0.2       0.30  F3 .29 3.9   F4 .20 4.4   F5 .43 4.5   F4 .26 2.4
    0.4+0.2       0.35  F3 .45 4.0   F4 .89 3.2   F5 .71 3.0   F4 .17 2.6
    0.533+0.267   0.10  ok .95 3.3   ok .93 2.9   ok .94 2.8   ok .94 2.7
    0.533+0.267   0.20  F5 .77 7.7   ok .90 4.3   ok .90 4.9   ok .89 5.5
    0.533+0.267   0.25  F4 .32 10.1  F5 .61 7.9   F5 .62 7.3   F5 .50 8.8
    0.533+0.267   0.30  F3 .38 8.8   F3 .31 7.6   F3 .34 7.7   F4 .49 8.1
    0.533+0.267   0.35  F3 .30 7.5   F4 .33 7.9   F4 .34 7.9   F4 .34 7.4
    0.667+0.333   0.10  ok .95 3.2   ok .95 3.5   ok .94 3.5   ok .93 3.8
    0.667+0.333   0.20  ok .97 2.7   ok .91 4.8   ok .89 5.0   ok .93 4.5
    0.667+0.333   0.25  ok .98 3.8   ok .94 5.2   ok .93 4.0   ok .93 4.6
    0.667+0.333   0.30  ok .97 5.1   F10 .78 4.7  ok .95 4.3   F5 .48 9.8
    0.667+0.333   0.35  F10 .89 6.5  F3 .25 7.8   F3 .27 7.9   F3 .26 9.0
    0.8+0.4       0.10  ok .97 4.5   ok .92 2.9   ok .92 2.9   ok .95 5.0
    0.8+0.4       0.20  ok .98 4.0   ok .96 4.3   ok .96 4.1   ok .96 5.2
    0.8+0.4       0.25  ok .98 4.1   ok .97 4.7   ok .96 4.5   ok .96 4.0
    0.8+0.4       0.30  ok .98 5.1   ok .97 4.6   ok .98 4.4   ok .97 4.3
    0.8+0.4       0.35  F3 .20 4.5   F5 .49 5.5   F3 .29 4.8   F4 .45 5.1
    0.6+0.2       0.10  F4 .50 3.6   ok .94 2.6   ok .92 2.4   ok .92 2.6
    0.6+0.2       0.20  F3 .45 2.9   ok .98 2.9   ok .97 3.2   ok .96 2.9
    0.6+0.2       0.25  F4 .49 5.5   ok .96 6.2   ok .94 5.3   ok .97 4.2
    0.6+0.2       0.30  F4 .48 6.8   F7 .84 7.9   F7 .84 8.4   ok .98 6.0
    0.6+0.2       0.35  F4 .46 7.6   F5 .57 7.7   F5 .60 7.7   F7 .73 10.3
    cells that walk         9            12           12           13

At the default delay of one control period (1 ms, with its delay design; no override):
``default`` 4/25, ``best`` (load + stiff + close) 13/25; robust and
paper gains with their defaults 1 and 0; ``paper best*``: the paper set with the best options
(measured with ``sim.sensor_delay`` 0.001 before that default) 4; robust with them 0 (4
without a fall).

    Ts + Td       L     default      best         robust       paper        paper best*
    0.4+0.2       0.10  F7 -.12 4.5  ok .88 1.3   F4 .30 4.2   F6 -.25 5.2  F7 -.10 3.7
    0.4+0.2       0.20  F4 .43 4.7   F6 .44 3.2   F4 .42 4.0   F5 .58 5.6   F7 .49 5.5
    0.4+0.2       0.25  F4 .35 4.8   F4 .37 9.4   F3 .31 2.4   F4 .35 4.7   F6 .03 4.7
    0.4+0.2       0.30  F3 .28 4.6   F4 .17 2.9   F3 .30 4.8   F3 .30 5.0   F5 .20 6.2
    0.4+0.2       0.35  F3 .17 4.3   F4 .60 5.3   F3 .30 3.3   F3 .22 5.3   F4 .06 4.5
    0.533+0.267   0.10  F4 .54 5.3   ok .95 3.1   F3 .27 7.9   F3 .42 4.3   ok .92 3.4
    0.533+0.267   0.20  F3 .38 5.6   ok .89 5.7   F3 .38 8.4   F4 .58 6.6   F4 .34 6.1
    0.533+0.267   0.25  F3 .31 6.7   F5 .56 9.2   F3 .26 7.5   F3 .29 6.2   F4 .40 6.7
    0.533+0.267   0.30  F3 .37 7.3   F4 .47 8.3   F3 .19 7.6   F3 .29 7.4   F4 .35 7.3
    0.533+0.267   0.35  F3 .39 10.5  F3 .38 8.2   F3 .19 6.5   F3 .30 8.0   F4 .31 7.4
    0.667+0.333   0.10  F4 .42 3.3   ok .95 3.2   F4 .44 8.4   F3 .27 3.4   ok .95 3.4
    0.667+0.333   0.20  F3 .32 3.2   ok .93 5.0   F4 .51 11.3  F4 .39 6.1   F5 .37 5.6
    0.667+0.333   0.25  F3 .29 4.1   ok .91 8.3   F4 .52 11.9  F4 .45 7.9   F5 .33 5.7
    0.667+0.333   0.30  F3 .30 4.8   ok .93 4.9   F3 .40 11.7  F4 .36 7.9   F5 .37 7.3
    0.667+0.333   0.35  F3 .35 7.4   F3 .25 8.2   F3 .31 9.7   F4 .34 7.6   F5 .56 9.1
    0.8+0.4       0.10  ok .97 3.3   ok .92 4.4   ok .97 7.9   F6 .58 3.5   ok .94 3.0
    0.8+0.4       0.20  ok .97 4.1   ok .97 4.9   F4 .29 13.3  F5 .39 6.0   ok .98 5.2
    0.8+0.4       0.25  ok .98 5.5   ok .96 3.9   F4 .50 10.0  F5 .49 7.0   F5 .17 7.8
    0.8+0.4       0.30  ok .98 6.6   ok .97 4.4   F3 .46 12.1  F5 .44 7.7   F5 .41 6.6
    0.8+0.4       0.35  F5 .44 6.5   F3 .32 4.9   F3 .44 12.4  F3 .29 5.2   F4 .42 7.1
    0.6+0.2       0.10  F4 .43 4.2   ok .92 2.8   F5 .68 7.8   F3 .31 3.6   F7 -.02 3.8
    0.6+0.2       0.20  F3 .48 7.0   ok .97 3.1   F3 .30 8.9   F4 .58 6.5   F4 .33 4.9
    0.6+0.2       0.25  F3 .31 6.1   ok .96 4.3   F3 .31 9.0   F5 .48 8.8   F4 .28 4.9
    0.6+0.2       0.30  F3 .27 7.2   ok .97 6.2   F3 .35 9.1   F4 .41 8.1   F4 .15 5.1
    0.6+0.2       0.35  F3 .27 7.5   F6 .66 9.8   F3 .32 9.1   F3 .33 7.1   F4 .10 5.7
    cells that walk         4            13           1            0            4

Not kept (same grid, 1 ms): ``landing_lean = "swing"`` (the swing's second half too) with stiff
+ close 7; lean DS + stiff + close 9; load + lean DS + close 11; load + stiff + lean DS + close
4 (the two laws together push the foot too far); the load law's damping b = 1000 N s/m 4
(15 without a fall, travel short), 4000: 11; a least load of 60 N from touchdown 9; stiff only
in z in the walking double supports (x, y compliant; a patch of ``Controller._foot_gains``) 13.
The must-show (every cell no fall, travel ≥ 0.9) is **not met**; what is left is in
``pattern.lateral``.

Beam occlusion (``controller.beam_occlusion``, default on — a beam whose ray may
meet a foot of the rigid model is invalid while it may, ``control.estimation.beam_occlusion``),
the 0.35 m column at 1 ms (``... out.json all 0.35``); before: the tables above.

    Ts + Td       L     default      best
    0.4+0.2       0.35  F3 .57 3.7   F5 .45 3.0
    0.533+0.267   0.35  F3 .39 10.7  F3 .38 8.4
    0.667+0.333   0.35  F3 .35 7.4   F3 .24 8.2
    0.8+0.4       0.35  ok .98 7.7   ok .97 5.2
    0.6+0.2       0.35  F3 .27 7.5   F6 .65 9.8
    cells that walk         1            1

The 0.8 s + 0.4 s cell walks now with either option set (before: F5, F3). In the cells that
still fall the beams do not meet a foot (no rangefinder hit with the prediction on, 1.0 s and
0.6 s + 0.2 s, best); the estimate fails in the late double support instead: the rear (root)
foot rolls onto its toe and the lasers read the roll as hinge deflection — at 1.0 s the error
follows ℓ × the rear sole's pitch (−18 mrad, −10 mm at lift-off), at 0.6 s + 0.2 s it reaches
11–16 mm in each double support (and 4–8 mm in some periods the prediction hands to the
IMU), then the fall. (The paper's gait with the best options shows the same, smaller: Δx_g
error 3.3 mm RMS, 20 mm largest, against 0.42 mm with the default options.)

The paper's gait (8 steps, 0.8 s + 0.4 s × 0.25 m, gravity-aware), Δx_g band RMS and travel:
default 5.45 mm 0.977 (0 ms), 5.39 mm 0.977 (1 ms); load + stiff 4.21 mm 0.963
(0 ms), 4.14 mm 0.960 (1 ms); best (with the closing step) 3.96 mm 0.964 (0 ms), 3.92 mm 0.960
(1 ms); lean DS 4.72 mm 0.981 (0 ms). Largest |Δx_g| 21.3 → 16.9 mm (load + stiff, 1 ms).

The agile preset (``'{"config": "examples/configs/agile_walking.toml"}'``) measured 2026-12-15,
1 ms delay: ``before``: without ``balance.front_lean_by_root_load`` and
``gait.swing_level_rate`` (18 of 25); ``after``: the preset with both (22 of 25).

    Ts + Td       L     before       after
    0.4+0.2       0.10  ok .92 1.5   ok .98 1.0
    0.4+0.2       0.20  F7 .27 4.5   ok .96 1.9
    0.4+0.2       0.25  F6 .27 4.7   F6 .21 4.0
    0.4+0.2       0.30  F5 .20 4.7   F9 .93 4.2
    0.4+0.2       0.35  F6 -.10 4.9  F5 .37 5.9
    0.533+0.267   0.10  ok .94 1.5   ok .98 1.5
    0.533+0.267   0.20  ok .92 2.6   ok .97 3.0
    0.533+0.267   0.25  ok .90 3.9   ok .96 4.4
    0.533+0.267   0.30  ok .89 6.0   ok .96 5.6
    0.533+0.267   0.35  F4 .42 7.0   ok .97 6.8
    0.667+0.333   0.10  ok .96 1.5   ok .99 3.3
    0.667+0.333   0.20  ok .94 1.9   ok .98 3.5
    0.667+0.333   0.25  ok .93 2.5   ok .96 3.3
    0.667+0.333   0.30  ok .91 3.8   ok .96 4.0
    0.667+0.333   0.35  ok .90 5.3   ok .97 5.1
    0.8+0.4       0.10  ok .97 2.9   ok .99 3.3
    0.8+0.4       0.20  ok .93 3.1   ok .98 4.0
    0.8+0.4       0.25  ok .91 3.4   ok .97 3.6
    0.8+0.4       0.30  ok .91 3.4   ok .96 3.5
    0.8+0.4       0.35  ok .91 4.4   ok .96 4.4
    0.6+0.2       0.10  ok .95 1.2   ok .99 1.3
    0.6+0.2       0.20  ok .94 2.7   ok .97 2.3
    0.6+0.2       0.25  ok .95 3.7   ok .96 3.7
    0.6+0.2       0.30  ok .95 4.6   ok .97 4.7
    0.6+0.2       0.35  F7 .68 7.4   ok .98 5.7
    cells that walk         18           22

(``before`` 0.533 s × 0.30 m walks but travels 0.89: it fell at step 9 with the code of earlier
that day, when the README's 17 of 25 for the preset were measured.)

Step adaptation (1 ms): ``before``: the preset without it (22 of 25); ``adapt``:
with ``balance.step_adaptation`` (now in the preset: 23); ``follow``: the preset with
``gait.swing_follows_lean`` (20; off); ``DS tilt``: a trial, not kept. It moved the COG
reference forward in the walking double supports by z_g θ, θ the rear frame's tilt from the
front sole's kinematic height −z_f / x_f, once the front sole carries 50 N (22; the paper's
gait 6.66 mm).

    Ts + Td       L     before       adapt        follow       DS tilt
    0.4+0.2       0.10  ok .98 1.0   ok .98 1.0   ok .99 1.1   ok .97 1.2
    0.4+0.2       0.20  ok .96 1.9   ok .96 1.9   F10 .94 3.4  ok .93 2.0
    0.4+0.2       0.25  F6 .32 4.3   F7 .07 3.9   F6 .34 5.2   ok .95 2.9
    0.4+0.2       0.30  F9 1.04 4.3  ok .95 3.6   F7 .57 3.3   F6 .33 7.9
    0.4+0.2       0.35  F6 .45 5.9   F6 .26 6.0   F5 .33 6.6   F5 .33 5.9
    0.533+0.267   0.10  ok .98 1.5   ok .98 1.5   ok .98 2.5   ok .97 4.9
    0.533+0.267   0.20  ok .97 3.0   ok .97 3.0   ok .96 3.4   ok .95 4.5
    0.533+0.267   0.25  ok .96 4.4   ok .96 4.0   ok .96 4.6   ok .95 5.4
    0.533+0.267   0.30  ok .96 5.6   ok .96 5.1   ok .97 5.6   ok .96 6.8
    0.533+0.267   0.35  ok .97 6.8   ok .97 6.8   F6 .65 7.5   F10 .96 9.3
    0.667+0.333   0.10  ok .99 3.3   ok .99 3.3   ok .98 2.8   ok .98 7.4
    0.667+0.333   0.20  ok .98 3.5   ok .98 3.5   ok .98 3.2   ok .96 6.3
    0.667+0.333   0.25  ok .96 3.3   ok .96 3.3   ok .96 3.1   ok .95 6.8
    0.667+0.333   0.30  ok .96 4.0   ok .96 4.0   ok .96 4.2   ok .96 7.5
    0.667+0.333   0.35  ok .97 5.1   ok .97 5.1   ok .97 5.2   ok .97 8.4
    0.8+0.4       0.10  ok .99 3.4   ok .99 3.4   ok .98 3.3   ok .99 6.9
    0.8+0.4       0.20  ok .98 3.9   ok .98 3.9   ok .98 4.5   ok .98 6.7
    0.8+0.4       0.25  ok .97 3.6   ok .97 3.6   ok .97 4.1   ok .97 6.9
    0.8+0.4       0.30  ok .96 3.5   ok .96 3.5   ok .97 4.0   ok .97 7.8
    0.8+0.4       0.35  ok .97 4.3   ok .97 4.3   ok .97 4.7   ok .97 8.4
    0.6+0.2       0.10  ok .99 1.3   ok .99 1.3   ok .98 0.8   ok .98 2.0
    0.6+0.2       0.20  ok .97 2.3   ok .97 2.0   ok .98 2.6   ok .96 2.0
    0.6+0.2       0.25  ok .96 3.7   ok .96 2.8   ok .97 3.8   ok .95 3.2
    0.6+0.2       0.30  ok .97 4.7   ok .96 4.0   ok .97 4.7   ok .97 4.5
    0.6+0.2       0.35  ok .98 5.7   ok .97 5.0   ok .98 5.5   ok .97 6.2
    cells that walk         22           23           20           22

Why the 0.4 s cells fall (the preset, 0.25 m; ``tests/test_cadence.py``). The swing leg's
momentum puts the true COP 56–78 mm behind the LIPM ZMP of the true COM late in single
support (on the heel edge; the paper's gait 30–36 mm). The hinge then leans back: Δx_g
−12 … −22 mm at touchdown. The rear root's frame is tilted by that lean and the heel roll,
and the encoder COG jumps back by 36–39 mm at each lift-off: the load is that far behind
the plan. The load's DCM error at lift-off grows −30, −58, −82, −97, −133 mm until the robot
falls sideways. Step adaptation shortens the steps (the 0.30 m cell: steps 3, 4, 6, 8 by
3.3–6.1 cm) and widens the last two (3.6, 4.9 cm). The swing-momentum pattern
(``gait.swing_momentum``, also at 30 % and 60 %) made the three cells fall sooner: the
controller's feed-forward through the ankle read the pattern's COG ZMP shift as spring load
and moved the motor side back (next table).

The swing leg's momentum (1 ms): ``before``: the preset without it (23 of 25);
``after``: with ``gait.swing_momentum`` and its consistent feed-forward
(``gait.swing_momentum_feedforward``, ``pattern.swing_momentum.feedforward_terms``; now in
the preset: 24); ``profile``: the preset as it was with ``gait.swing_profile =
"sole_margins"`` (``pattern.swing_profile``: the swing's peak deceleration 25 % lower; 23,
off). Also measured: the swing-momentum pattern with the old feed-forward at 0.4 s falls at
0.25 m (step 6) and 0.35 m (step 5); the preset with ``balance.dcm_uses_lasers`` 22 (walks
0.4 s × 0.25 m, loses 0.4 s × 0.30 m and 0.533 s × 0.35 m, band RMS 4.5–6.5 mm at 1.2 s);
the new preset with the profile at 0.4 s × 0.35 m falls after 10 steps (travel 1.00,
sideways over the last support sole: the closing step never takes load).

    Ts + Td       L     before       after        profile
    0.4+0.2       0.10  ok .98 1.0   ok .96 2.3   ok .98 1.3
    0.4+0.2       0.20  ok .96 1.9   ok .95 2.7   ok .96 2.3
    0.4+0.2       0.25  F7 .07 3.9   ok .95 3.0   F7 -.15 5.0
    0.4+0.2       0.30  ok .95 3.6   ok .97 3.3   ok .96 4.3
    0.4+0.2       0.35  F6 .26 6.0   F8 .10 6.1   F5 .29 5.0
    0.533+0.267   0.10  ok .98 1.5   ok .98 1.4   ok .98 1.9
    0.533+0.267   0.20  ok .97 3.0   ok .98 4.1   ok .97 3.9
    0.533+0.267   0.25  ok .96 4.0   ok .97 4.4   ok .96 5.5
    0.533+0.267   0.30  ok .96 5.1   ok .97 5.4   ok .96 6.9
    0.533+0.267   0.35  ok .97 6.8   ok .98 6.4   ok .96 8.2
    0.667+0.333   0.10  ok .99 3.3   ok .98 0.8   ok .98 3.3
    0.667+0.333   0.20  ok .98 3.5   ok .98 1.1   ok .98 3.6
    0.667+0.333   0.25  ok .96 3.3   ok .96 3.3   ok .96 4.0
    0.667+0.333   0.30  ok .96 4.0   ok .96 4.1   ok .96 5.1
    0.667+0.333   0.35  ok .97 5.1   ok .97 5.2   ok .97 6.4
    0.8+0.4       0.10  ok .99 3.4   ok .99 1.7   ok .99 3.2
    0.8+0.4       0.20  ok .98 3.9   ok .99 1.6   ok .98 3.7
    0.8+0.4       0.25  ok .97 3.6   ok .97 1.3   ok .97 3.5
    0.8+0.4       0.30  ok .96 3.5   ok .96 2.4   ok .96 3.9
    0.8+0.4       0.35  ok .97 4.3   ok .96 3.1   ok .97 4.8
    0.6+0.2       0.10  ok .99 1.3   ok .97 3.2   ok .98 1.7
    0.6+0.2       0.20  ok .97 2.0   ok .96 4.1   ok .97 3.3
    0.6+0.2       0.25  ok .96 2.8   ok .96 5.1   ok .96 4.4
    0.6+0.2       0.30  ok .96 4.0   ok .98 6.3   ok .97 5.7
    0.6+0.2       0.35  ok .97 5.0   ok .98 6.8   ok .97 7.0
    cells that walk     23           24           23

The load share (1 ms): ``before``: the preset without it (the previous table's ``after``);
``share``: with ``balance.load_share_from_zmp_cmd`` (the load law's share from the
stabilizer's ZMP; now in the preset: 24). Also measured: the preset with
``balance.dcm_uses_lasers`` 23 (loses 0.6 s + 0.2 s × 0.35 m: it falls after its 10 steps).

    Ts + Td       L     before       share
    0.4+0.2       0.10  ok .96 2.3   ok .96 2.3
    0.4+0.2       0.20  ok .95 2.7   ok .95 2.9
    0.4+0.2       0.25  ok .95 3.0   ok .97 3.1
    0.4+0.2       0.30  ok .97 3.3   ok 1.01 3.7
    0.4+0.2       0.35  F8 .10 6.1   F10 .86 6.7
    0.533+0.267   0.10  ok .98 1.4   ok .98 1.1
    0.533+0.267   0.20  ok .98 4.1   ok .98 4.1
    0.533+0.267   0.25  ok .97 4.4   ok .98 4.9
    0.533+0.267   0.30  ok .97 5.4   ok .98 5.8
    0.533+0.267   0.35  ok .98 6.4   ok .99 6.7
    0.667+0.333   0.10  ok .98 0.8   ok .98 0.8
    0.667+0.333   0.20  ok .98 1.1   ok .98 2.3
    0.667+0.333   0.25  ok .96 3.3   ok .96 3.6
    0.667+0.333   0.30  ok .96 4.1   ok .97 4.3
    0.667+0.333   0.35  ok .97 5.2   ok .98 5.3
    0.8+0.4       0.10  ok .99 1.7   ok .99 2.0
    0.8+0.4       0.20  ok .99 1.6   ok .99 1.4
    0.8+0.4       0.25  ok .97 1.3   ok .98 1.4
    0.8+0.4       0.30  ok .96 2.4   ok .97 2.4
    0.8+0.4       0.35  ok .96 3.1   ok .97 3.2
    0.6+0.2       0.10  ok .97 3.2   ok .97 3.3
    0.6+0.2       0.20  ok .96 4.1   ok .96 4.6
    0.6+0.2       0.25  ok .96 5.1   ok .97 5.5
    0.6+0.2       0.30  ok .98 6.3   ok .98 6.6
    0.6+0.2       0.35  ok .98 6.8   ok .99 7.2
    cells that walk     24           24

The paper's gait (8 steps) with the preset: travel 0.9715, band RMS 1.30 mm (before: 0.971,
3.47 mm).

The gyro's heading (1 ms): ``imu``: the previous table's preset with the gyro's heading
(``"controller.odometry": "imu"``); ``heading``: and ``balance.heading_pelvis_on_support``
(both now in the preset: 25 of 25; the preset before them 24, its 0.4 s + 0.2 s × 0.35 m cell
fell at 8.86 s). The cause: the support feet turn on their bushes, and the straight gait's
frame kept yaw 0 (the README's "The fastest longest cell"). ``imu`` alone lost the push
table's early backward cell (9.5 N s); ``heading`` keeps it (10).

    Ts + Td       L     imu          heading
    0.4+0.2       0.10  ok 0.99 2.3  ok 0.99 2.3
    0.4+0.2       0.20  ok 0.98 2.9  ok 0.98 2.9
    0.4+0.2       0.25  ok 0.99 3.4  ok 0.99 3.2
    0.4+0.2       0.30  ok 0.99 3.5  ok 0.99 3.5
    0.4+0.2       0.35  ok 1.00 4.1  ok 0.99 4.3
    0.5333+0.2667 0.10  ok 0.99 2.5  ok 0.99 2.4
    0.5333+0.2667 0.20  ok 0.99 4.1  ok 0.99 4.1
    0.5333+0.2667 0.25  ok 0.99 5.1  ok 0.99 5.2
    0.5333+0.2667 0.30  ok 0.99 6.2  ok 0.99 6.1
    0.5333+0.2667 0.35  ok 0.99 7.0  ok 0.99 6.9
    0.6667+0.3333 0.10  ok 0.99 0.7  ok 0.99 0.7
    0.6667+0.3333 0.20  ok 0.99 2.2  ok 0.99 2.2
    0.6667+0.3333 0.25  ok 0.98 3.6  ok 0.99 3.7
    0.6667+0.3333 0.30  ok 0.99 4.3  ok 0.99 4.4
    0.6667+0.3333 0.35  ok 0.99 5.5  ok 0.99 5.5
    0.8+0.4       0.10  ok 0.99 2.0  ok 0.99 1.9
    0.8+0.4       0.20  ok 1.00 1.4  ok 1.00 1.5
    0.8+0.4       0.25  ok 0.99 1.3  ok 0.99 1.3
    0.8+0.4       0.30  ok 0.99 2.4  ok 0.99 2.4
    0.8+0.4       0.35  ok 0.99 3.2  ok 0.99 3.2
    0.6+0.2       0.10  ok 0.99 3.3  ok 0.99 3.3
    0.6+0.2       0.20  ok 0.99 5.0  ok 0.99 5.0
    0.6+0.2       0.25  ok 0.99 5.7  ok 0.99 5.7
    0.6+0.2       0.30  ok 0.99 6.8  ok 1.00 6.8
    0.6+0.2       0.35  ok 1.00 7.4  ok 1.00 7.4
"""

import json
import sys
from concurrent.futures import ProcessPoolExecutor

from flexbiped.params import Config, with_overrides
from flexbiped.params.config import load_config
from flexbiped.sim.walk import run_walk

CELLS = [(2 * T / 3, T / 3) for T in (0.6, 0.8, 1.0, 1.2)] + [(0.6, 0.2)]
LENGTHS = (0.10, 0.20, 0.25, 0.30, 0.35)


def cell(args: tuple) -> tuple:
    ctrl, ss, ds, length, over = args
    over = dict(over)
    base = load_config(over.pop("config")) if "config" in over else Config()
    o = {"gait.steps": 10, "gait.single_support": ss, "gait.double_support": ds,
         "gait.step_length": length, **over}
    _, s, _ = run_walk(with_overrides(base, o), ctrl)
    return args, {"fell": s["fell"], "steps": s["steps_completed"],
                  "travel": s["travelled_distance"] / s["planned_distance"],
                  "band_rms_m": s["metrics"].get("dx_g_true_band_rms_m")}


if __name__ == "__main__":
    ctrl, over, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
    keep = ({round(float(p), 4) for p in sys.argv[4].split(",")}
            if len(sys.argv) > 4 and sys.argv[4] != "all" else None)
    keep_l = ({round(float(x), 4) for x in sys.argv[5].split(",")} if len(sys.argv) > 5
              else None)
    tasks = [(ctrl, round(ss, 4), round(ds, 4), L, over) for ss, ds in CELLS for L in LENGTHS
             if (keep is None or round(ss + ds, 4) in keep)
             and (keep_l is None or round(L, 4) in keep_l)]
    rows = []
    with ProcessPoolExecutor(2) as ex:
        for (_, ss, ds, L, _), r in ex.map(cell, tasks):
            print(ss, ds, L, r, flush=True)
            rows.append({"single_support": ss, "double_support": ds, "step_length": L, **r})
    with open(out, "w") as f:
        json.dump({"controller": ctrl, "overrides": over, "cells": rows}, f, indent=1)
