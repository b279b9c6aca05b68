# Walk-only demo: standing, six 0.25 m steps, standing. Toro-sized humanoid (79.2 kg, CoM ≈ 0.85 m).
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
      - {foot: left,  at: [1.00,  0.1, 0.0]}
      - {foot: right, at: [1.25, -0.1, 0.0]}
      - {foot: left,  at: [1.25,  0.1, 0.0]}
