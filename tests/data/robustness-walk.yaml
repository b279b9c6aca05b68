# A short walk for tests/robustness_test.cpp: standing, four 0.25 m steps, standing — walk.yaml's robot and timing with
# two footsteps fewer (plan 4.4 s instead of 5.8 s), so that its robustness scan and re-simulations stay within CTest's
# budget. The second single support (walk_single_support's push instant) is a step between two steps, as in walk.yaml.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: foot_center}
swing:   {height: 0.08}
start:   {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
sequences:
  - gait: walk
    footsteps:
      - {foot: right, at: [0.25, -0.1, 0.0]}
      - {foot: left,  at: [0.50,  0.1, 0.0]}
      - {foot: right, at: [0.75, -0.1, 0.0]}
      - {foot: left,  at: [0.75,  0.1, 0.0]}
