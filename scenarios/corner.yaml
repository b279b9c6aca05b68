# A fast walk through a 90° corner of radius 3 m to a stop (issue 16; slowed by issue 17): the footsteps and their
# timing are generated from the route below (docs/routes.md); `walkrun plan scenarios/corner.yaml --out DIR` also
# writes DIR/expanded.yaml, the explicit scenario it planned.
#
# - path: 12 m along +x, then 12 m along +y; the corner is rounded to an arc of min_turn_radius 3 m (s = 9 … 13.7 m
#   along the rounded path of 22.7 m).
# - speed: from rest to 2.0 m/s by 5 m, held to 18 m, to rest at the end, followed within the gait law's 0.5 m/s²
#   (docs/routes.md). 2.0 m/s stays below the walk-to-run speed √(0.5 g h) = 2.17 m/s (Froude 0.5, h =
#   robot.leg_length 0.96 m), so it walks all the way: 47 footsteps, the walking steps at the law's reach cap
#   (0.565 m) from 1.0 m/s on, the cadence rising with the speed.
# - Issue 16 shipped 2.6 m/s, running from x ≈ 6.4 m through the corner. Its runs take the law's (Alexander's) step
#   of 0.9 m and more, and a trailing foot that lifts off at rest is then left up to 1.022 m behind the CoM: beyond
#   the 0.96 m leg (`walkrun verify`'s swing reach, issue 17). The simulated robot got through it only by using its
#   arms as reaction wheels (9406 N m at a shoulder, limit 60); with the arms within their limits it falls. At
#   2.0 m/s the swinging soles stay within 0.955 m. Running in routes waits for a running step law that fits the
#   swing leg (docs/routes.md, "Feasibility").
# - walking.vrp_height 0.90 m (thesis.yaml's 0.85 m before the joint stops, issue 18): at 0.85 m the long steps of
#   0.8 m/s asked the crouched stance ankle for 0.99 rad of dorsiflexion, past its −0.8 rad, and with the stops the
#   ankles and the trailing hip's extension (0.6 rad) sat on their stops: RMS DCM 2.5 / 2.4 / 21.0 mm (vertical
#   above the thesis' 12.1 mm), 10.8 mm of stance slip. At 0.90 m: RMS DCM 1.8 / 1.9 / 3.0 mm, every joint within
#   its range to 0.6 mrad, the stance knee 53° at mid single support (was 71°), the largest peak 1.12 × its limit
#   (was 1.37 ×); `walkrun verify` passes with the swing reach 0.9523 m of 0.96 (0.88 m: 2.6 mm vertical, 1.26 ×).
# - robot, touchdown_height, min_apex_drop and focus_depth are thesis.yaml's; the route replaces
#   the scenario-wide single/double support, stance and apex height with the gait law's (docs/routes.md, "What the
#   result keeps from the base"), so the values below are placeholders the expansion overwrites.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.90, double_support: 0.12, single_support: 0.60, ecmp: foot_center, transfer: 0.40}
running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.0}
swing:   {height: 0.08}
route:
  path: [[0, 0], [12, 0], [12, 12]]
  min_turn_radius: 3.0
  speed: [[0, 0.0], [5, 0.8], [18, 0.8], [23, 0.0]]
  floor: 0.0
