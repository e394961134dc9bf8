"""The swing foot on ground the pattern does not know: touchdown-ended swings (issue 16).

The pattern (``pattern.walking_pattern``) plans every swing from z = 0 to z = 0 of the support
sole's plane: a flat floor. On other ground the swing meets it early (a step up, an up-ramp:
the foot jams, the swing law presses it into the ground) or late (a step down: the foot is
dropped from the height the ground falls away). :class:`TerrainSwing` reshapes the swing-foot
reference the walker hands the whole-body controller (``balance.terrain_swing``), support-foot
frame heights (the walker's world reference shares them: the controller's origin stays at
z = 0), as the encoders measure the foot:

1. **Lift-off at the foot's height, landing at the ground's.** The swing starts at z₀ (the
   rear foot's height in the new support frame: minus the height it was landed on) and ends at
   the landing height h: the ground estimate at the landing (``GroundEstimator.height_at``)
   where the map shows an *edge* on the swing's path (``GroundEstimator.edge_between`` beyond
   ``EDGE_MIN``) and |h| ≥ ``map_min``, else 0 — the flat plan in the support frame:
   z_ref = lift(s) + z₀ + (h − z₀) b(s), b = 10s³ − 15s⁴ + 6s⁵ (s = τ/T_ss). Across an edge
   *up* the foot rises within the first ``RISE`` of the swing, then moves forward, over the
   landing by ``X_END``; across an edge *down* it moves forward first and drops after
   ``X_END``; both ``CLEARANCE`` higher until ``X_END`` (the toe clears the riser, the heel
   the upper level: the swing sole pitches toe-up by up to 0.15–0.25 rad in mid-swing, which
   lowers the heel ≈ 1.2 cm). The walker's ``_fill`` raises the foot by the lean the lasers
   see where the rigid model puts it too low.
2. **Touchdown** (the DOB's reaction-force estimate rises, ``estimation.touchdown``): the
   swing ends there. A touchdown more than ``hold_above`` from the planned landing (the
   encoders' height less the lean, ``estimation.ground.sole_lean``) holds the foot at the
   height it touched (higher ground than planned: early; lower: late); nearer, it is the
   landing and the foot follows the plan down onto it, pressing as on the level floor. x, y
   go on along the plan (``hold_early_xy`` off: holding x, y at an early heel strike left the
   foot 4.5 cm short on the −5° ramp and tipped the robot over its toe). Across a mapped edge
   down, a touchdown in single support farther than ``terrain_walk.HOLD_DISTANCE`` from the
   landing is a *scrape* (the heel on the upper level): the detector re-arms (:meth:`scrape`).
3. **Late touchdown** (no contact at the planned touchdown T): the swing goes on downward at
   ``descend_speed`` (at most ``max_extension`` below the planned landing, for at most
   ``late_limit``) until the contact, then as 2. After the limit the foot is held where it is.
4. **The COG height follows the terrain**: during the double support after a landing at
   height h_c (support frame: the held height, or the planned one), the COG reference rises by
   h_c b(σ) (σ over the double support), so that at the root switch (the landed foot becomes
   the root, its sole the new z = 0) the COG reference z stays continuous (:meth:`cog_height`).

Measured (``examples/terrain_cases.py --stabilizer --ground-estimator torque --set
balance.terrain_swing=true``; gravity-aware, 8 steps; fell / travel / Δx_g error RMS;
2026-12-15; the default delay is one period, 1 ms):

=================  ======================  =============================
case               sensor delay 0          sensor delay 0.001 s
=================  ======================  =============================
flat               8/8, 98.1 %, 1.8 mm     8/8, 98.4 %, 1.9 mm
slope:-5@0.4       8/8, 103.1 %, 2.3 mm    8/8, 103.1 %, 2.5 mm
step:0.02@0.77     8/8, 98.7 %, 2.5 mm     8/8, 98.6 %, 2.6 mm
step:-0.02@0.77    8/8, 99.7 %, 2.9 mm     8/8, 99.7 %, 3.0 mm
slope:5@0.4        falls 7.18 s            falls 7.12 s
rough:0.01@0.4     falls 5.50 s            falls 5.51 s
step:±0.02@0.4     falls 5.53 / 5.77 s     falls 5.55 / 5.75 s
=================  ======================  =============================

Why the delayed step up fell (8.54 s) and what fixed it, in order: (1) its 4th landing came
1 cm short (0.845 m), the heel bushes 5 mm behind the edge at 0.77 m: as support the foot
stood on its toe bushes and rotated heel-down (−0.10 rad), the robot tipped back — now a
landing straddling a mapped edge moves off it (:func:`clear_of_edge`: +2.1…2.6 cm there);
(2) the map then read the 5th landing 12 mm below the upper level, h − z₀ = 9 mm < ``RISE_MIN``:
the swing moved forward low and its toe struck the riser — now an edge of ``EDGE_RISE``
alone makes it rise first; (3) the rise-first swing's deceleration loaded the DOBs by 21 N
with the foot 23 mm up, a touchdown held in the air — now a held touchdown must keep its load
``confirm`` (``unloaded`` in the counts). The previous ``hold_above`` 12.5 mm cure is not
needed (it broke the undelayed step down). Tried and dropped: ``map_pitch`` (gated by
``GroundEstimator.plane_at``) with ``cog_lean`` on the +5° ramp: falls earlier (7.18 s at
0.4 m, 7.66 s at 0.77 m, against 7.15 / 8.23 s); the final stance on the −5° ramp at 1 ms
(in an earlier measurement that day) tipped forward at 13.5 s, the COG held along the sole normal.

What each choice bought (same table, one switch back): the map's heights on ramps
(``map_height`` without the edge test): −5° falls at 6.7 s (the map's −13 mm at the first
landing on the ramp, on top of the model's own +15 mm error there); holding every touchdown
at its height: the −5° ramp falls at 7.2 s (the heel strikes first, the foot never presses
flat); the rise-first profile without clearance: the 2 cm step up falls at 7.9 s (the
toe-up sole lands on the edge's corner and slides back); the descent straight through the
plan onto a step down: falls at 7.6 s (the heel meets the upper level 10 cm before the edge).
Flat walking with ``terrain_swing`` is unchanged (98.1 % / 97.9 % with the delay, against
98.2 % / 98.3 % without it; the previous version's 83 % with the delay is gone). The margins
are thin: ``hold_above`` = 12.5 or 15 mm walks the delayed step up (8/8, 98.5 %) but the step
down then falls at 12.03 s, in the final stance (its last touchdown missed, the late search
ran 3 cm into the ground). Tried and dropped: a compliant landing that let the landed sole's
pitch target follow the ankle for 0.2 s after touchdown (then held): on the level floor the
rigid model's relative sole pitch drifted to −0.04…−0.08 rad (the hinges' deflections) and
the walk fell at 5.5 s; shifting the COG reference by z_g tan 5° on the up-ramp (true slope,
as an oracle): still falls (8.3–8.6 s at 0.77 m).

Why the +5° ramp still falls (with ``balance.terrain_lean``, which keeps
the COG over the ankle along gravity on a tilted sole: ``control.balance.terrain_lean``).
Measured on ``slope:5@0.77`` (the first landing fully on the ramp, no straddle), in order:
(1) the swing lands 5–7 mm above its plan (the ramp) still descending at ≈ 0.15 m/s and the
stiff single-support swing law presses it to the plan: 120–300 N for ≈ 40 ms, the rear foot
unloads for a moment, the COP jumps to the front toe; (2) the front foot bounces off and
stays off the whole double support (its DOB load ≈ 0; the rigid model has it at z = 0: the
rear hinge's backward lean, −20 mm Δx_g, puts it ≈ 10 mm higher than the model); (3) with
the rear sole alone the COP sits on its heel (−83 mm) and its outer edge (+137 mm, margin 0)
while the plan moves the COG onto the front foot: the rear sole turns toe-up 0.05 rad, the
lateral DCM overshoots by 45 mm, and at lift-off the landed foot takes the whole load on its
outer edge and the robot falls outward (7.8–8.1 s). On the level floor the front foot
carries 80–365 N from 0.2 s into the double support, on its toe's bushes (true COP +120 mm;
the DOB's τ̂_ankle/F̂_z reads 80–113 mm). Tried and dropped (each: the table's flat, ±5°
rows; none walked +5°): the landed sole's pitch from the ground's turn after touchdown (the
encoders' relative pitch 50 ms after it; the level walk fell at 10.2 s); a compliant landed
pitch in double support (falls at 5 s on the level floor); the sole turned by the DOB's COP
estimate while it stands on its toe (the front foot carries nothing to estimate on the
ramp; −5° fell at 6.7 s); the map's pitch through ``plane_at`` (reads −0.08…+0.003 where
the ramp is +0.087: the map's ±10 mm there); pressing at most 2–4 mm under the contact;
``hold_above`` 3–5 mm; ``gait.double_support_load`` on the landed height (the compliant
double-support gains follow its −30 mm command by 7 mm), also with stiff double supports;
lowering the landed foot by the lean's change in double support (−5° fell at 7.8 s).

Why the +5° ramp from 0.4 m falls, traced at 0 and 1 ms
(the same): the 2nd landing (x = 0.375 m) straddles the ramp's start (toe on the ramp, sole
toe-up 0.027–0.043 rad) and in its double support carries 0–20 N for 0.15 s; as the support
foot in the 3rd step its COP sits on the heel edge (−81 mm) from mid-single-support, the COG
stalls (0.32–0.34 m against 0.32–0.40 m on the level floor) and the sole turns toe-up about
its heel, 0.043 → 0.074 rad at the touchdown, 0.166 rad at the end of the search. The 3rd
swing (the first onto the ramp) ends 34 mm above the ground's 20 mm in the world and never
touches: the late search lowers it 30 mm in the rear sole's frame while the sole's turn
raises it as fast (world z 34 → 37 mm); the search gives up (``lost``) at 0.3 s, and the COG
rise then stepped down by 27 mm in one period (:meth:`cog_height`): both feet left the
ground for 70 ms. Not the front-foot bounce of the 0.77 m trace above: there is no contact.

Three switches, each off (measured 2026-12-15 with the table's
command, 8 steps, GA, fell / travel; base = all off, as main). ``relower`` and
``soft_landing`` made the −5° ramp fall and were removed after the measurement):

===================  ================  ================  ================  ================
case, delay 0 / 1ms  base              cog_follows_      relower           soft_landing
                                       search
===================  ================  ================  ================  ================
flat                 98.1 / 98.5 %     98.1 / 98.5 %     97.7 / 100.4 %    99.5 / 99.5 %
slope:5@0.4          7.11 / 7.07 s     6.68 / 6.67 s     6.89 / 6.94 s     6.68 / 6.63 s
slope:-5@0.4         103.1 / 103.1 %   103.0 / 103.0 %   7.72 / 7.61 s     7.62 / 7.73 s
rough:0.01@0.4       5.50 / 5.51 s     5.50 / 5.51 s     5.55 / 5.56 s     5.54 / 5.52 s
step:0.02@0.77       98.7 / 98.4 %     98.5 / 99.2 %     98.8 / 98.6 %     99.5 / 99.7 %
step:-0.02@0.77      98.5 / 99.7 %     99.7 / 99.7 %     97.5 / 103.6 %    99.7 / 99.5 %
===================  ================  ================  ================  ================

``cog_follows_search`` removes the 70 ms flight: the +5° walk travels 31 % of the plan, not
8–13 %, but still falls (6.7 s: the rear sole's turn, above); level, −5°, ±2 cm unchanged
to 0.8 % (Δx_g error 1.82 against 1.84 mm level); IMU seeds 0–3 (``--set sim.seed=N``,
1 ms) walk level, −5°, ±2 cm on each (98.5–98.6 %, 103.0–103.1 %, 98.5–99.7 %), as with it
off (98.3–98.7 %, 103.1 %, 98.4–99.7 %); +5° 6.67 s on each (off: 7.05–7.07 s), rough
5.51 / 6.71 / 5.20 / 8.45 s (off: 5.51 / 6.69 / 5.20 / 8.71 s). The hand-written driver
(``examples/run_controller_loop.py --scenario walk --stabilizer --terrain T --set
controller.ground_estimator=torque --set balance.terrain_swing=true --seed N``, N = 0–3,
``--set balance.terrain_cog_follows_search=true``): level 98.4–99.0 %, −5° 104.3–104.6 %,
±2 cm 99.8–101.7 % walk on every seed, +5° falls at 6.67 s (31.5 %; off 7.05–7.07 s,
4.7–5.5 %). Off by default: it changes the level walk, slightly.
Earlier it tipped the −5° ramp's final stance at 1 ms (11.53 s): the fusion's bias-step
rest (now ``DeflectionFusion(monitor_hold=...)``, off by default) did the same to that stance in the
driver.
``relower`` (the landed foot re-lowered while it carries < 10 N): on the −5° ramp the 4th
landing comes down on its toe (−0.175 rad, the ramp −0.087), loses its load 0.2 s into the
double support, is lowered 4 mm more onto the toe, and as the support foot rolls over it
(7.7 s). ``soft_landing`` delays the touchdowns (level: 7 of 8 late, against 1) and the −5°
ramp falls at 7.6–7.7 s. None of the three reaches the +5° ramp's cause: the rear sole
straddling the ramp's start.

Also tried and dropped here: (1) the landed foot's ankle roll following
its DOB roll torque from the touchdown, φ̇ = −(τ̂₅ − τ̂_free) / b, |φ| ≤ 0.06 rad (a
``swing_roll`` beside ``swing_pitch`` in the controller): b = 30 N m s/rad: the level walk
fell at 7.0 s — in double support the landed ankle carries the lateral weight transfer's
torque (up to 14 N m at 330 N: the plan's COP 43 mm off the ankle), which the law took for
the ground's roll and ran to −0.044 rad; gated to loads below 60–100 N it did nothing for
rough (5.62–5.78 s at 0.4 m, 9.2–9.7 s at 0.77 m) and b ≤ 10 tipped the level walk again;
the other sign fell at 4.8 s on every case. (2) The sole tilt's rate gate opened
(``SoleTilt`` rate_gate 0.05 → 0.2 rad/s, ``terrain_lean``): +5° from 0.4 m falls at 8.09 s
(5 steps, 40 %), others 6.3–7.4 s: the lean comes 0.4 s late either way — the damage is
done at 4.65–4.75 s, when the straddling sole, lifted onto its toe (its heel 5 mm above the
floor: it carried 0–20 N for the first 0.15 s of its double support), takes the weight on
its toe tip (COP +120 mm) and settles heel-down 0.019 → 0.035 rad, decelerating the COG;
its COP is on the heel from 5.1 s. (3) ``balance.lift_off_hold`` with the terrain swing:
no lift-off held, unchanged. Next, not built: treat a slope change under the sole
like an edge (:func:`clear_of_edge`, from the map's slope change) or hold the COG over the
heel's limit (the COP at the heel edge for 0.3 s of single support is measurable from the
DOB's ankle torque, ``SoleTilt``).

The +5° ramp traced from 1.0 m (1 ms, the must-show
command, ``--cases slope:5@1.0``: falls 9.46 s, 30 %). No sole straddles the ramp's start
there: the 4th landing's toe (x = 1.005 m) lies 5 mm over it (0.4 mm up), the 5th
(x = 1.11 m, sole 1.02–1.24 m) is the first fully on it. In order (simulator's truth):
(1) the 5th swing lands with its sole parallel to the level rear sole (pitch 0.022 rad, the
ramp 0.087): toe first, heel 14 mm up; it carries 0–60 N through its double support;
(2) as the support foot it stands on its toe for 0.13 s (true COP +120 mm, the COG 65 → 53 mm
behind the ankle: ≈ 3 m/s² backward) until its heel comes down at 8.37 s; (3) flat on the
ramp, the root frame is pitched 0.087 rad: the COG law holds the COG over the ankle along the
sole's normal, z_g tan 5° ≈ 49 mm behind the gravity line (x_cmd −28 mm in the sole frame,
the true COG −78 mm in the world at 8.5 s); from 8.5 s the COP sits on the heel edge (−80 mm)
and the sole turns toe-up about its heel, 0.09 → 0.30 rad by 9.0 s; the 6th swing, in that
turning frame, ends ≈ 100 mm above the ramp (``lost``) and the robot falls. The Δx_g
estimate's error against the truth: RMS 1.8 mm until the 5th single support (12.6 mm at
most, at root switches), 8.9 mm (max 19) in the toe phase (2), 6.4 mm (max 15) in
8.45–8.8 s, 45 mm (max 71; −88 against −17 mm at 9.0 s) in 8.8–9.0 s, once the sole has
turned 0.15–0.3 rad: the fall, not its cause. Why ``balance.terrain_lean`` does not help
(same walk, with it: 9.47 s, 27 %):
its sole tilt ψ follows the truth (0.087 against 0.087–0.093 at 8.45–8.5 s), but the lean
reads ψ only through ``SoleTilt.static``, which the 0.05 rad/s rate gate holds at 0.016 from
8.3 to 9.15 s — the sole never rests on the ramp (0.087 → 0.110 rad in 8.45–8.7 s, the heel
turn beginning) — so the lean stays 0.6 mm where ≈ 48 mm is asked; the gate opens at 9.2 s,
in the fall (lean 80 mm). Oracle runs (diagnosis only, not kept: the true ramp pitch handed
to ``pitch``): the landing pitch alone 9.93 s / 41 %; with the COG lean by the landed pitches
(``cog_lean``) 10.14 s / 92 % — the heel turn of (3) then comes 0.4 s later, after the COG
has stalled 20 mm behind the ankle, and ends the walk the same way.

Built (``balance.terrain_landing_pitch``, off by default): the landing's pitch from a line
through the map's *single-support* samples under the landing sole
(``GroundEstimator.line_at``: in double support the rear sole turns toe-up about its heel by
0.01–0.02 rad, which the rigid model misses, and the map there read the ramp 10–19 mm low;
in single support within 3 mm; the raw reading r̄ − l τ κ, not the filter's lagging
ground), read over the first 0.6 of the swing, moved at most 0.5 rad/s, 0 below 3°
(``terrain_walk.LANDING_PITCH_MIN``: the reads on level ground ±0.025, on the −5° ramp's
uniform part up to 0.037) and left alone where the line's residual exceeds 4 mm (a step edge:
0.3–2.3 mm on ramps and level ground, 5.7–26 mm across the 2 cm steps); the map turned into
each new support frame by the landed pitch (``GroundEstimator.turn``); the COG lean
z_g tan(Σ landed pitches) (``cog_lean``) blended in over 0.6 of the single support and taken
out of the stabilizer's measured COG, as ``terrain_lean`` does. Measured (must-show command
plus ``--set balance.terrain_landing_pitch=true``, 8 steps; delay 0 / 1 ms): the 5th landing
on ``slope:5@1.0`` is pitched 0.070 rad (truth 0.087; the patch under its heel, mapped in
the previous frame, reads +5 mm off: the re-rooting's landed height from the double-support
map); ``slope:5@1.0`` 9.36 s / 64 %, 10.05 s / 82 % (without: 9.42 s / 28 %, 9.46 s / 30 %);
``slope:5@0.77`` 7.78 s / 75 %, 8.48 s / 50 % (8.15 s / 16 %, 8.07 s / 36 %): its 4th landing,
the first on the ramp, read 0.10; ``slope:5@0.4`` unchanged (7.11 / 7.07 s: the laser zero
taken over the ramp, and the straddling 2nd landing's line is no ramp); level, −5°, ±2 cm at
0.77 m and rough unchanged to the digit (no landing is pitched there), also for IMU seeds 0–3.
Still falling. With the oracle pitch and the blended lean (10.19 s, 91 %) the single support
on the ramp goes as on the level floor until 8.6 s (true COG −57 → +36 mm over the ankle, as
−66 → +32 mm on the level floor), then the support sole lifts its heel (pitch 0.087 → 0.053
rad at 8.65–8.72 s, true COP on the toe edge, +120 mm) while the stabilizer asks the ZMP at
−50 mm and the COG lags its reference by 38 mm: the COG falls back behind the ankle (−4 mm at
9.05 s) and the heel turn of (3) follows (0.09 → 0.29 rad, the 6th swing lost). On the level
floor the COP moves to the heel at the end of each single support instead. Next, not
built: why the ankle drives the COP to the toe there (the whole-body law against the
stabilizer's ZMP on a pitched root); the pattern on a slope (the LIPM along gravity, the
push-off that lifts the COG 22 mm a step); a search in the gravity frame (gyro) for the swing
that the turning sole lifts.

Why the ankle drove the COP to the toe late in the
first single support on the ramp, against the stabilizer's ZMP (``slope:5@1.0``, 1 ms, with
``terrain_landing_pitch``; the root switch onto the ramp at 8.20 s, single support to
9.00 s). Two terms outside the LIPM on the pitched root, both measured against the
simulator's truth:
(1) **the lean's blend**: the COG reference leans z_g tan θ = 38.4 mm over 0.48 s
(``terrain_walk.LEAN_BLEND``), a motor-side acceleration of up to ±0.96 m/s² the pattern's
ZMP does not carry; its deceleration half loads the hinge by M a / K_g ≈ 24 mm: true Δx_g
+25.9 mm at 8.68 s (+8.7 mm at the same phase on the level floor), 26 N m on the hinge, the
true COP +75…+96 mm at 8.63–8.73 s while the stabilizer asked −48 mm; the DCM then lags
(8.6 mm against its reference's 82 mm at 8.9 s) and the COP sits on the heel edge.
(2) **the feed-forward's gravity**: ``control.feedforward`` took gravity along the pitched
sole's −z, read the 38 mm lean as a toppling offset and commanded the motor side at x_d/1.4
(≈ 11 mm behind) expecting an 11 mm forward deflection that never comes (on the gravity
line the spring carries nothing); the reaction-force term then pulled it back by the
difference. With the lean as a step at the root switch and the level feed-forward, the toe
phase is gone (COP −5…−30 mm at 8.6–8.7 s) but the encoder COG lags its reference by 9 mm
(+14 mm ahead on the level floor) and the true COG ends the single support 69 mm behind the
ankle (level +25 mm): falls at 9.97 s, 57 %.
The fix (``balance.terrain_pitch_feedforward``, on with ``terrain_landing_pitch`` and an IMU;
``terrain_landing_pitch`` itself stays off by default): the
pendulum inverse with gravity tilted by the root's pitch (``PendulumInverse.pitch``), the
lean a step at the root switch (the frame's coordinates jump by it: the world COG stays
put; the stabilizer's switch continuity sees only the usual hinge jump, −29 mm), and the
root's pitch re-measured by the IMU (``estimation.sole_tilt``, mean over 0.15–0.3 s after
the switch, ``terrain_walk.TILT_READ``), the lean and the feed-forward's gravity moved to
it over 0.3–0.75 s. Why the IMU: the map's landing pitch is off by ≈ −0.02 rad on odd
steps (0.068 for 0.087 up, −0.113 for −0.087 down; ±0.02 alternating by foot on the
level floor, below the 3° threshold there); with the map's pitch alone the +5° walk from
1.0 m walked on seed 0 only (seeds 1–3 fell at 11.2 s) and the −5° one fell at 11.4 s
(13.3 s without the option); with the true pitch (oracle, diagnosis only) both walked. The
IMU read 0.0827 / 0.0917 (up) and −0.0850 / −0.0806 rad (down) for the first two pitched
roots. Measured (the table's command plus ``--set balance.terrain_landing_pitch=true``,
``--set balance.terrain_pitch_feedforward=false`` → without it; 8 steps; delay 0 / 1 ms):

================  ==================================  ==================================
case              delay 0                             delay 0.001 s
================  ==================================  ==================================
slope:5@1.0       9.36 s, 64 % → 9.43 s, 76 %         10.05 s, 82 % → 8/8, 98.5 %
slope:-5@1.0      8/8, 98.3 % → 8/8, 98.9 %           13.27 s, 91 % → 8/8, 100.4 %
slope:5@0.77      7.78 s, 75 % → 7.80 s, 74 %         8.49 s, 50 % → 8.34 s, 45 %
slope:5@0.4       7.11 s → 7.11 s                     7.07 s → 7.07 s
flat, −5°@0.4,    unchanged to the digit (no root is pitched: the feed-forward's pitch
±2 cm @0.77       stays 0, the level form bit for bit, and the IMU corrects nothing)
================  ==================================  ==================================

IMU seeds 0–3 (1 ms): ``slope:5@1.0`` 8/8, 98.2–98.5 % on each (without: falls at
10.04–10.05 s, 80–82 %); ``slope:-5@1.0`` 8/8, 98.8–100.4 % (without: falls at
11.95–13.27 s); level, −5° from 0.4 m and ±2 cm at 0.77 m as without the option on each.
Not fixed: ``slope:5@1.0`` without the delay falls sideways at 9.43 s — the 5th sole (the
first on the ramp) lands 14 mm further in (y 0.084 against 0.098 m with the delay), rolls
onto its outer edge (y_COP +0.165 m from 8.75 s) and the lateral DCM runs away; the 0.77 m
and 0.4 m starts fail at the first landing on or across the ramp's start, as before (at
0.77 m the first landing on the ramp, pitched 0.102, strikes at 1.4 kN, both feet leave the
ground at 7.2 s, and the IMU read in that bounce gives 0.052 rad). Tried and dropped: reading
the IMU only while the sole rests (``SoleTilt.rate`` < 0.1 rad/s, ≥ 75 samples): too few
samples on the ramps from 1.0 m, no correction, and both fell again (12.78 s up, 11.40 s
down, 1 ms).

All positions are support-foot frame [m], times log time [s]. Nothing here reads the simulator.
"""

from __future__ import annotations

import math

import numpy as np

from flexbiped.control.estimation.touchdown import TouchdownDetector

#: A swing rising more than ``RISE_MIN`` [m] (start to landing) rises within the first
#: ``RISE`` of the single support, before it moves forward.
RISE_MIN = 0.01
RISE = 0.3
#: The rise-first swing reaches its landing's x, y at ``X_END`` of the single support and
#: stays ``CLEARANCE`` [m] higher until then (it comes down onto the top from above).
X_END = 0.8
CLEARANCE = 0.02
#: Only over an edge: the map's largest height change across 4 cm on the swing's path
#: beyond this [m] (a 2 cm step reads 16–24 mm; a 5° ramp 3.5 mm).
EDGE_MIN = 0.008
#: The edge alone makes a swing rise first (drop last) from this height [m]
#: (``TerrainSwing.rise_from_edge``): the map's 2 cm steps read 17–20 mm; on the −5° ramp it
#: showed spurious edges of 13 mm (map artefacts behind the lifted foot), and rising there
#: tipped the walk (falls at 7.8 s / 8.9 s with the delay) where the flat swing walks.
EDGE_RISE = 0.015


#: A landing whose sole would straddle a mapped edge moves so that the sole clears it by
#: ``EDGE_CLEAR`` [m] (the edge's map position to ±5 mm, the landing's placement to ±1 cm),
#: by at most ``EDGE_SHIFT`` [m] (:func:`clear_of_edge`).
EDGE_CLEAR = 0.015
EDGE_SHIFT = 0.06


def clear_of_edge(x: float, edge_x: float, heel: float, toe: float,
                  clear: float = EDGE_CLEAR, max_shift: float = EDGE_SHIFT) -> float:
    """The landing x [m] moved off an edge at ``edge_x`` [m] (both along the support sole's
    x): unchanged if the sole [x − heel, x + toe] [m] clears the edge by ``clear``; else the
    smaller of the moves forward (heel ``clear`` ahead of the edge) and backward (toe
    ``clear`` behind it), if it is at most ``max_shift``; else unchanged (NaN ``edge_x``:
    unchanged). Why: a sole straddling a step edge stands on the bushes of one end only
    (the others over the riser's void or against its corner) and pivots about that end as
    the ZMP passes to the other: on the 2 cm step up at 0.77 m with the 1 ms loop delay the
    4th landing fell 1 cm short (x = 0.845 m), its heel bushes 5 mm behind the edge; as the
    support foot it rotated heel-down to −0.10 rad and the robot tipped backward."""
    if math.isnan(edge_x) or not (x - heel - clear < edge_x < x + toe + clear):
        return x
    forward = edge_x + heel + clear - x
    backward = edge_x - toe - clear - x
    move = forward if forward <= -backward else backward
    return x + move if abs(move) <= max_shift else x


def blend(s: float) -> tuple[float, float, float]:
    """b(s) = 10s³ − 15s⁴ + 6s⁵ on [0, 1] (clamped) and its first two derivatives in s."""
    if s <= 0.0:
        return 0.0, 0.0, 0.0
    if s >= 1.0:
        return 1.0, 0.0, 0.0
    s2 = s * s
    return (s2 * s * (10.0 - 15.0 * s + 6.0 * s2), 30.0 * s2 * (1.0 - s) ** 2,
            60.0 * s * (1.0 - s) * (1.0 - 2.0 * s))


class TerrainSwing:
    """One swing at a time: its start and landing heights, touchdown, and the late extension.

    Args:
        dt: control period [s].
        descend_speed: the late swing's downward speed [m/s].
        max_extension: how far below the planned landing it may go [m].
        late_limit: how long after the planned touchdown it may search [s].
        detector: the touchdown detector (default ``TouchdownDetector(dt)``).

    State (read by the walker and loggers): ``step`` the swing's step index (0: none yet),
    ``contact`` and ``landing`` (x, y, z) where the foot touched (support frame of the swing),
    ``z0``, ``h`` the start and landing heights, ``events`` [(t, step, kind)] with kind
    ``early``, ``on_time``, ``late`` or ``lost`` (the late limit ran out).
    """

    #: Landing height and sole pitch from the ground estimator's map (else 0: the swing
    #: lands where the touchdown detector finds the ground).
    map_height = True
    map_pitch = False
    #: Map slopes below this are taken as level [–] (0.035 ≈ 2°).
    pitch_min = 0.035
    #: The COG reference leans along gravity over a pitched support sole (the walker, from
    #: ``support_pitch``: the landings' map pitches summed).
    cog_lean = False
    #: Map heights smaller than this are taken as level [m] (the map's ±4 mm on a level walk).
    map_min = 0.01
    #: An early touchdown (or one far from the plan) holds the foot in x, y too.
    hold_early_xy = False
    #: A landed foot is held at its touchdown height only if that lies more than this above
    #: the planned landing [m] (else it follows the plan's descent, pressing onto the ground
    #: as on the level floor); None: always held.
    hold_above: float | None = 0.01
    #: The descent lowered by the lean where the model puts the foot too high.
    lean_descent = False
    #: Re-plan the pattern from the actual landing (walker).
    replan = True
    #: The COG height and the next start follow the foot's touchdown height (encoders).
    front_from_contact = False
    #: Touchdowns declared farther than ``terrain_walk.HOLD_DISTANCE`` from the planned
    #: landing in single support taken as scrapes (at most this many per swing).
    max_scrapes = 1
    #: A touchdown held above the plan must keep its load this long [s], else the swing goes
    #: on (:meth:`_unconfirmed`; at most ``max_unloads`` per swing).
    confirm = 0.03
    max_unloads = 2
    #: Rise first (drop last) where the mapped edge alone is ``RISE_MIN`` high (:meth:`_rising`).
    rise_from_edge = True
    #: Landings moved off mapped edges (:func:`clear_of_edge`; the walker).
    edge_clear = True
    #: In the double support the COG rise follows the late search's depth until the foot
    #: lands (:meth:`cog_height`), not 0 until the landing and then the landed height
    #: (the walker sets it from ``balance.terrain_cog_follows_search``).
    cog_follows_search = False
    #: The landing's sole pitch from a line fitted to the map's single-support samples
    #: under the landing sole (``GroundEstimator.line_at``; the walker, each period of the
    #: swing's first ``LANDING_PITCH_UNTIL``), the map turned into each new support frame
    #: by the landed pitch (``GroundEstimator.turn``); the walker sets it from
    #: ``balance.terrain_landing_pitch`` (:mod:`control.terrain_walk`).
    landing_pitch = False
    #: With ``landing_pitch``: the controller's pendulum-inverse feed-forward runs with
    #: gravity tilted by ``support_pitch`` (``control.feedforward``; the walker sets it from
    #: ``balance.terrain_pitch_feedforward``, :class:`control.terrain_walk.TerrainWalk`).
    pitch_feedforward = False

    def __init__(self, dt: float, descend_speed: float = 0.1, max_extension: float = 0.05,
                 late_limit: float = 0.3, detector: TouchdownDetector | None = None):
        self.dt = dt
        self.descend_speed = descend_speed
        self.max_extension = max_extension
        self.late_limit = late_limit
        self.detector = detector if detector is not None else TouchdownDetector(dt)
        self.step = 0
        self.h_map = math.nan
        self.edge = 0.0
        self.events: list[tuple[float, int, str]] = []
        #: The support sole's pitch to the world [rad] (+: toe up), from the map pitches of
        #: the landings (the walker sums them at each root switch).
        self.support_pitch = 0.0
        #: (step, shift [m]) of each landing moved off an edge (:func:`clear_of_edge`)
        self.edge_moves: list[tuple[int, float]] = []
        self._reset(math.nan, 0.0, 0.0, 0.0, math.nan, math.nan, 0.0)

    def _reset(self, t0: float, z0: float, h: float, pitch: float, T: float, T_ss: float,
               pitch0: float) -> None:
        self.t0, self.z0, self.h, self.pitch, self.pitch0 = t0, z0, h, pitch, pitch0
        self.T, self.T_ss = T, T_ss
        self.contact = False
        self.landed = False  # contact, or the late search gave up
        self.landing: tuple[float, float, float] | None = None
        self.hold_xy = False
        self.scrapes = 0
        self.unloads = 0
        self.x_move = None
        self.lean_at_landing = 0.0
        self._late_z = h
        self.z_extension = 0.0

    # -- the walker's calls ------------------------------------------------------------------
    def lift_off(self, t: float, step: int, z0: float, h: float, T: float, T_ss: float,
                 pitch: float = 0.0, pitch0: float = 0.0,
                 move: tuple[tuple[float, float], tuple[float, float]] | None = None) -> None:
        """Swing ``step`` starts at t [s] from height z₀ [m] toward a landing h [m] at the
        planned touchdown T [s] after a single support of T_ss [s]; ``pitch``, ``pitch0``: the
        ground's pitch at the landing and under the lifted foot, relative to the support
        sole [rad] (+: the ground rises forward); ``move``: the swing's (x, y) from and to,
        world frame [m] (a swing onto higher ground then rises before it moves)."""
        self.step = step
        self.h_map = math.nan  # the ground estimator's map at the landing (telemetry) [m]
        self.edge = 0.0  # the largest edge on the swing's path (walker, from the map) [m]
        self._reset(t, z0, h, pitch, T, T_ss, pitch0)
        self.x_move = move
        self.detector.start_swing(t)

    def update(self, t: float, tau_swing: np.ndarray, J_swing: np.ndarray,
               foot: tuple[float, float, float], lean: float = 0.0) -> str | None:
        """One period from lift-off until the foot has landed: the swing leg's DOB load
        torques (6,) [N m] and its sole's Jacobian over them (3, 6), and the swing sole's
        measured position ``foot`` (support frame, the encoders') [m] and ``lean`` [m], how
        much higher the rigid model puts it than it is (``estimation.ground.sole_lean``;
        see :meth:`shape`). Returns the touchdown's kind the period it is declared
        (``early`` / ``on_time`` / ``late`` / ``lost``), else None."""
        det = self.detector
        if self.contact and self._unconfirmed(t, tau_swing, J_swing):
            self.scrape(t, "unloaded")  # no contact after all: the swing goes on
            return None
        if self.landed or self.step == 0:
            return None
        before = det.counts()
        if det.update(t, tau_swing, J_swing, self.T):
            self.contact = self.landed = True
            self.landing = tuple(float(v) for v in foot)
            self.lean_at_landing = lean
            after = det.counts()
            kind = next(k for k in ("early", "late", "on_time") if after[k] != before[k]) \
                if after != before else "late"
            self.hold_xy = kind == "early" and self.hold_early_xy
            self.events.append((t, self.step, kind))
            return kind
        if t > self.T + self.late_limit:
            self.landed = self.hold_xy = True  # give up the search: hold the foot there
            self.landing = tuple(float(v) for v in foot)
            self.lean_at_landing = lean
            self.events.append((t, self.step, "lost"))
            return "lost"
        return None

    # -- the reference ------------------------------------------------------------------------
    def shape(self, t: float, buf: np.ndarray, single: bool,
              origin: tuple[float, float] = (0.0, 0.0), lean: float = 0.0) -> None:
        """Reshape the swing entries of the walker's reference buffer (``LiveSample._buf``:
        pos 0–2, vel 6–8, acc 12–14, world frame: the support frame shifted by ``origin``
        (x, y) [m]; the pattern's flat-floor swing in it) for the current swing at t [s]: in
        single support (``single``) and in the double support after it while the foot is not
        yet the root. Heights are the rigid model's (the encoders'), as the swing law
        measures the foot; in the air the walker adds the lean the lasers see (its
        ``_fill``, raising the foot only). A landed foot is held at the model's height of its
        landing (``lean`` unused there: following the lean's change while both feet stand
        — the model sees the landed foot move by it — closed a loop through the COG height
        that lifted the front foot 5 cm in the final double support of a level walk and
        tipped the robot; the compliant double-support gains take the difference)."""
        if self.step == 0:
            return
        if self.landing is not None:  # held where it touched (or where the search ended)
            x, y, z = self.landing
            if self.hold_xy:  # held in x, y too (``hold_early_xy``, or the search ran out)
                buf[0], buf[1] = x + origin[0], y + origin[1]
                buf[6:8] = 0.0
                buf[12:14] = 0.0
            if self._held_up():
                if not self.hold_xy and single and t < self.T and \
                        (self._rising() or self._dropping()):
                    self._rise_xy((t - self.t0) / self.T_ss, buf)
                buf[2], buf[8], buf[14] = z, 0.0, 0.0
                return
            if not (single and t < self.T):  # near the planned landing: lands there
                buf[2], buf[8], buf[14] = self.h, 0.0, 0.0
                return
            if self.hold_xy:
                buf[2], buf[8], buf[14] = z, 0.0, 0.0
                return
            # else the plan's descent goes on (below)
        if single and t < self.T:
            s = (t - self.t0) / self.T_ss
            dz = self.h - self.z0
            if self._rising() or self._dropping():
                # up onto higher ground: rise first (b over the first RISE of the swing),
                # move forward after (x, y); down onto lower ground: forward first, drop
                # after X_END; both CLEARANCE higher until X_END: the toe clears the riser,
                # the heel the edge, and the sole comes down onto the ground from above
                self._rise_xy(s, buf)
                if self._rising():
                    b, db, ddb = blend(s / RISE)
                    r = 1.0 / (RISE * self.T_ss)
                else:
                    b, db, ddb = blend((s - X_END) / (1.0 - X_END))
                    r = 1.0 / ((1.0 - X_END) * self.T_ss)
                c, dc, ddc = self._clearance(s)
                buf[2] += c
                buf[8] += dc
                buf[14] += ddc
            else:
                b, db, ddb = blend(s)
                r = 1.0 / self.T_ss
            # the walker's _fill raised the foot by the lean where the model puts it too low;
            # where it puts it too high, lower it over the descent (its second half)
            w = blend(2.0 * s - 1.0)[0]
            buf[2] += self.z0 + dz * b + (w * min(lean, 0.0) if self.lean_descent else 0.0)
            buf[8] += dz * db * r
            buf[14] += dz * ddb * r * r
            return
        # late: past the planned touchdown without contact, search downward
        ext = min(self.descend_speed * max(t - self.T, 0.0), self.max_extension)
        self.z_extension = ext
        buf[2] = self.h - ext
        buf[8] = -self.descend_speed if ext < self.max_extension else 0.0
        buf[14] = 0.0

    def _rising(self) -> bool:
        """Up across an edge: the landing (or, where the map misreads the landing's height,
        an edge of ``EDGE_RISE`` itself) lies ``RISE_MIN`` above the start. Why the edge
        too: on the delayed 2 cm step up the map read the upper level 12 mm low
        (h − z₀ = 9 mm), the swing moved forward low and its toe struck the riser's corner
        (early touchdown, fall)."""
        dz = self.h - self.z0
        if self.rise_from_edge and self.edge >= EDGE_RISE:
            dz = max(dz, self.edge)
        return dz > RISE_MIN and self.edge > EDGE_MIN and \
            self.x_move is not None

    def _dropping(self) -> bool:
        """Down across an edge (the landing or the edge ``RISE_MIN`` below the start)."""
        dz = self.h - self.z0
        if self.rise_from_edge and self.edge <= -EDGE_RISE:
            dz = min(dz, self.edge)
        return dz < -RISE_MIN and self.edge < -EDGE_MIN and \
            self.x_move is not None

    def _rise_xy(self, s: float, buf: np.ndarray) -> None:
        """x, y [m] of the rise-first (drop-last) swing at phase s: from the start to the
        landing by b over [RISE, X_END] ([0, X_END]) of the single support (world frame, as
        ``buf``)."""
        (x0, y0), (x1, y1) = self.x_move
        s0 = RISE if self._rising() else 0.0
        m, dm, ddm = blend((s - s0) / (X_END - s0))
        q = 1.0 / ((X_END - s0) * self.T_ss)
        buf[0], buf[6], buf[12] = x0 + (x1 - x0) * m, (x1 - x0) * dm * q, \
            (x1 - x0) * ddm * q * q
        buf[1], buf[7], buf[13] = y0 + (y1 - y0) * m, (y1 - y0) * dm * q, \
            (y1 - y0) * ddm * q * q

    def _clearance(self, s: float) -> tuple[float, float, float]:
        """The rise-first swing's extra height (z, ż, z̈) [m, m/s, m/s²] at phase s:
        ``CLEARANCE`` b(s/RISE) (1 − b((s − X_END)/(1 − X_END)))."""
        a, da, dda = blend(s / RISE)
        ra = 1.0 / (RISE * self.T_ss)
        e, de, dde = blend((s - X_END) / (1.0 - X_END))
        re = 1.0 / ((1.0 - X_END) * self.T_ss)
        u, du, ddu = 1.0 - e, -de * re, -dde * re * re
        da, dda = da * ra, dda * ra * ra
        C = CLEARANCE
        return C * a * u, C * (da * u + a * du), C * (dda * u + 2.0 * da * du + a * ddu)

    def pitch_offset(self, t: float) -> float:
        """The swing sole's pitch target relative to the support sole [rad] (+: toe up,
        following ground that rises forward): from the lifted foot's ground to the landing's,
        by b(s); held once landed."""
        if self.step == 0:
            return 0.0
        if self.landed or t >= self.T:
            return self.pitch
        b = blend((t - self.t0) / self.T_ss)[0]
        return self.pitch0 + (self.pitch - self.pitch0) * b

    def cog_height(self, t: float, t_ds0: float, T_ds: float, z_front: float | None = None
                   ) -> tuple[float, float, float]:
        """The COG reference's rise (z, ż, z̈) [m, m/s, m/s²] at t [s] in the double support
        from t_ds0 lasting T_ds [s] toward the landed foot's height [m] (support frame, the
        encoders' at its landing, where it is held; ``z_front`` instead if given): at the
        root switch the COG reference z relative to the new root is then continuous (to the
        few millimetres the held foot moves); 0 before a landing.

        With ``cog_follows_search``, before the landing the rise goes toward the late
        search's current depth h − e(t) (``z_extension``) instead of 0: the landing (at that
        depth, to the swing law's tracking error) then changes nothing, where before the
        COG reference stepped by the landed height times b(σ_l) the period the foot landed.
        Measured without it on the +5° ramp from 0.4 m (0 and 1 ms): the late search gave up
        0.3 s into the 0.4 s double support with the foot 30 mm below the plan, the COG
        reference stepped down by 30 mm × b(0.75) = 27 mm in one period, the legs pulled the
        body down faster than it falls, and both feet left the ground for 70 ms (then
        1320 N at the landing)."""
        if self.landing is None:
            if not (self.cog_follows_search and self.step > 0 and self.z_extension > 0.0):
                return 0.0, 0.0, 0.0
            h, vh = self.h - self.z_extension, (-self.descend_speed
                                                if self.z_extension < self.max_extension
                                                else 0.0)
        else:
            h, vh = (self.z_front if z_front is None else z_front), 0.0
        b, db, ddb = blend((t - t_ds0) / T_ds)
        return h * b, h * db / T_ds + vh * b, h * ddb / T_ds ** 2 + 2.0 * vh * db / T_ds

    @property
    def z_landed(self) -> float:
        """Where the landed foot is held [m] (support frame of the swing): its touchdown
        height, or the planned landing's where ``hold_above`` lets it follow the plan."""
        if self.landing is None:
            return self.h
        return self.landing[2] if self._held_up() else self.h

    @property
    def z_front(self) -> float:
        """The landed foot's height [m] the COG height and the next swing's start follow
        (support frame of the swing): the encoders' at its touchdown with
        ``front_from_contact``, else :attr:`z_landed`."""
        if self.front_from_contact and self.landing is not None:
            return self.landing[2]
        return self.z_landed

    def scrape(self, t: float, kind: str = "scrape") -> None:
        """The touchdown just declared is no landing (the walker: far from the planned
        landing in single support; or :meth:`update`: the load vanished): the swing goes on
        and the detector searches again; the event is counted as ``kind``."""
        self.contact = self.landed = self.hold_xy = False
        self.landing = None
        if kind == "scrape":
            self.scrapes += 1
        else:
            self.unloads += 1
        t_e, step, _ = self.events[-1]
        self.events[-1] = (t_e, step, kind)
        self.detector.rearm(t)

    def _unconfirmed(self, t: float, tau_swing: np.ndarray, J_swing: np.ndarray) -> bool:
        """A touchdown held above the plan (:meth:`_held_up`) whose load F̂_z falls below
        half the detector's threshold within ``confirm`` [s] of its declaration (at most
        ``max_unloads`` per swing). Why: the rise-first swing's deceleration at the end of
        its forward move loads the swing leg's DOBs by ≈ 20 N (the threshold) with the foot
        in the air; on the delayed 2 cm step up the 5th swing was declared landed 23 mm above
        the upper level and held there, and the robot fell forward over the hanging foot."""
        det = self.detector
        if self.unloads >= self.max_unloads or not self._held_up() or \
                t > det.t_contact + self.confirm or det._base is None:
            return False
        f = det.force_estimate(tau_swing, J_swing) - det._base
        return bool(f[2] < 0.5 * det.threshold)

    def _held_up(self) -> bool:
        """The landed foot is held at its touchdown height (``hold_above``: the touchdown,
        less the lean the lasers see, lies that much above the planned landing)."""
        if self.hold_above is None or self.landing is None:
            return self.landing is not None
        return abs(self.landing[2] - self.lean_at_landing - self.h) > self.hold_above

    def counts(self) -> dict[str, int]:
        """Touchdowns by kind so far (``early``, ``late``, ``on_time``, ``lost``)."""
        out = {"early": 0, "late": 0, "on_time": 0, "lost": 0, "scrape": 0, "unloaded": 0}
        for _, _, kind in self.events:
            out[kind] += 1
        return out
