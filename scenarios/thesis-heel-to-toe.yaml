# Fig. 6.2 of the thesis: the ch. 6 walk–run–walk scenario of thesis.yaml (five sequences of three footsteps,
# walking steps 0.25 m with T_DS = 0.12 s, T_SS = 0.6 s; running steps 0.4 m with T_s = 0.12 s) with
# - the walking eCMP moving from heel to toe: two waypoints 4 cm behind and ahead of the sole centre along
#   the step (heel_to_toe 0.04 m, within the 0.22 m sole), and
# - the running force focus 0.3 m below the foot plane (focus_depth 0.3), which lets the leg force swing
#   forward through the stance like a virtual pivot below the foot.
# The other values and their reasons are those of thesis.yaml.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: heel_to_toe, heel_to_toe: 0.04, transfer: 0.40}
running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.3}
swing:   {height: 0.08}
start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
sequences:
  - gait: walk
    footsteps:
      - {foot: right, at: [0.25, -0.1, 0.0]}
      - {foot: left,  at: [0.50,  0.1, 0.0]}
      - {foot: right, at: [0.75, -0.1, 0.0]}
  - gait: run
    footsteps:
      - {foot: left,  at: [1.15,  0.1, 0.0]}
      - {foot: right, at: [1.55, -0.1, 0.0]}
      - {foot: left,  at: [1.95,  0.1, 0.0]}
  - gait: walk
    footsteps:
      - {foot: right, at: [2.35, -0.1, 0.0]}
      - {foot: left,  at: [2.60,  0.1, 0.0]}
      - {foot: right, at: [2.85, -0.1, 0.0]}
  - gait: run
    footsteps:
      - {foot: left,  at: [3.25,  0.1, 0.0]}
      - {foot: right, at: [3.65, -0.1, 0.0]}
      - {foot: left,  at: [4.05,  0.1, 0.0]}
  - gait: walk
    footsteps:
      - {foot: right, at: [4.45, -0.1, 0.0]}
      - {foot: left,  at: [4.70,  0.1, 0.0]}
      - {foot: right, at: [4.70, -0.1, 0.0]}
