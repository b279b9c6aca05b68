# Fig. 6.8 of the thesis: walking and running over stepping stones of different heights and lateral offsets.
# Walk three stones up to +6 cm, run over four stones between −2 and +5 cm with lateral offsets up to
# ±6 cm, walk two stones, run three more, and walk down to the floor.
# - apex_height 0.91 m above the next stone: above the walking CoM height (Δz_vrp = 0.85 m above the current
#   stone) by at least 0.02 m even where the next stone is 4 cm lower, so every apex stays reachable from the
#   walk-to-run stance. (0.93 m, before issue 17, asked the right leg for 0.9633 m in the swing that lifts off the
#   last walking stone — beyond robot.leg_length 0.96 m, `walkrun verify`'s swing reach. 0.92 m passed verify with
#   0.9591 m, but in simulation that swing's knee straightened in the flight and bent backward, to −1.77 rad, and the
#   robot ended its walk on it; with the controller's knee guard it fell at 4.0 s. 0.91 m keeps the knees forward:
#   docs/simulation.md, "Joint ranges".)
# - touchdown_height 0.88 m and a longer stance T_s = 0.16 s: the peak leg force is 3.14 body weights (measured:
#   max force_z / (m g) of `walkrun plan scenarios/stepping-stones.yaml`). Tried: 0.91 / 0.89 m fell in simulation
#   at 4.5 s (with the knee guard on); an apex of 0.90 m leaves a stance of the second run taking off falling, which
#   the planner refuses.
# - heel-to-toe walking eCMP (Fig. 6.2 style) and a focus 0.1 m below each stone.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: heel_to_toe, heel_to_toe: 0.03, transfer: 0.40}
running: {stance: 0.16, apex_height: 0.91, touchdown_height: 0.88, min_apex_drop: 0.01, focus_depth: 0.1}
swing:   {height: 0.10}
start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
sequences:
  - gait: walk
    footsteps:
      - {foot: right, at: [0.25, -0.12, 0.02]}
      - {foot: left,  at: [0.50,  0.10, 0.04]}
      - {foot: right, at: [0.75, -0.08, 0.06]}
  - gait: run
    footsteps:
      - {foot: left,  at: [1.15,  0.14, 0.05]}
      - {foot: right, at: [1.55, -0.04, 0.02]}
      - {foot: left,  at: [1.95,  0.16, -0.02]}
      - {foot: right, at: [2.35, -0.10, 0.00]}
  - gait: walk
    footsteps:
      - {foot: left,  at: [2.75,  0.10, 0.03]}
      - {foot: right, at: [3.00, -0.12, 0.03]}
  - gait: run
    footsteps:
      - {foot: left,  at: [3.40,  0.06, 0.00]}
      - {foot: right, at: [3.80, -0.14, -0.02]}
      - {foot: left,  at: [4.20,  0.10, 0.01]}
  - gait: walk
    footsteps:
      - {foot: right, at: [4.60, -0.10, 0.0]}
      - {foot: left,  at: [4.85,  0.10, 0.0]}
      - {foot: right, at: [4.85, -0.10, 0.0]}
