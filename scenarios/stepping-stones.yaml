# Fig. 6.8 of the thesis: walking and running over stepping stones of different heights and lateral offsets.
# Walk three stones up to +6 cm, run over four stones between −2 and +5 cm with lateral offsets up to
# ±6 cm, walk two stones, run three more, and walk down to the floor.
# - apex_height 0.91 m above the next stone: above the walking CoM height (Δz_vrp = 0.85 m above the current
#   stone) by at least 0.02 m even where the next stone is 4 cm lower, so every apex stays reachable from the
#   walk-to-run stance. (0.93 m, before issue 17, asked the right leg for 0.9633 m in the swing that lifts off the
#   last walking stone — beyond robot.leg_length 0.96 m, `walkrun verify`'s swing reach. 0.92 m passed verify with
#   0.9591 m, but in simulation without joint stops that swing's knee straightened in the flight and bent backward,
#   to −1.77 rad, and the robot ended its walk on it. docs/simulation.md, "Joint ranges and stops".)
# - touchdown_height 0.87 m and a longer stance T_s = 0.16 s: the peak leg force is 3.35 body weights (measured:
#   max force_z / (m g) of `walkrun plan scenarios/stepping-stones.yaml`). With the joint stops (issue 18) the former
#   0.88 m fell at 4.9 s: the run-to-walk landing asked an ankle for more dorsiflexion than its −0.8 rad. Measured
#   with the stops over apex 0.90–0.93 × touchdown 0.87–0.90 × stance 0.14–0.18 s: at 0.87 m every apex of 0.90–0.92
#   m stands to the end (0.90 m / 0.18 s: the planner refuses a stance taking off falling); at 0.88 m some stand, some
#   lean 0.12 rad into a hip stop; at 0.89–0.90 m all fall, and at 0.93 m all but 0.87 m / 0.18 s. Since footstep
#   moves keep the replan state and the swing foot's target stays within reach (2026-12-25), apex 0.91 m with
#   touchdown 0.88 m stands (an ankle stop carries 103 N m at most), 0.89 m stands leaning on a hip stop with 3.5 kN m,
#   and 0.90 m falls at 5.74 s; 0.87 m stays, the height with the most room.
# - heel-to-toe walking eCMP (Fig. 6.2 style) and a focus 0.1 m below each stone.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: heel_to_toe, heel_to_toe: 0.03, transfer: 0.40}
running: {stance: 0.16, apex_height: 0.91, touchdown_height: 0.87, min_apex_drop: 0.01, focus_depth: 0.1}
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
