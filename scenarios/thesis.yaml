# The walk–run–walk scenario of thesis ch. 6 (Figs. 6.1, 6.3–6.7): five sequences — walk, run, walk, run,
# walk — of three footsteps each, from standing to standing, for a Toro-sized humanoid.
#
# Fixed by the thesis: walking steps 0.25 m, T_DS = 0.12 s, T_SS = 0.6 s, eCMP at the foot centre;
# running steps 0.4 m, T_s = 0.12 s, force focus on the foot plane; mass 79.2 kg (Toro, ch. 8).
# Chosen here (the thesis leaves them open):
# - vrp_height 0.85 m: Toro's CoM stands ≈ 0.85–0.9 m above the soles with slightly bent 0.8 m legs; on level
#   ground the walking CoM height equals Δz_vrp, so b = √(0.85/9.81) = 0.294 s.
# - touchdown_height 0.86 m and apex_height 0.90 m: a 4 cm ballistic drop (0.18 s flights) keeps the legs
#   near the walking height and the landing speed at 0.9 m/s; with T_s = 0.12 s the stance carries the
#   body weight of a whole 0.30 s cycle, so the mean stance force is 2.5 and its peak 3.76 body weights
#   (measured: `walkrun plan scenarios/thesis.yaml`, max force_z / (m g)); min_apex_drop 0.01 m as in ch. 4.
# - step width 0.20 m (feet at y = ±0.10 m), the standing width; foot 0.22 m × 0.10 m (Toro's sole).
# - the run-to-walk stance lands 0.4 m after the last running footstep, like every running step.
robot:   {mass: 79.2, gravity: 9.81, foot: {length: 0.22, width: 0.10}}
walking: {vrp_height: 0.85, double_support: 0.12, single_support: 0.60, ecmp: foot_center, transfer: 0.40}
running: {stance: 0.12, apex_height: 0.90, touchdown_height: 0.86, min_apex_drop: 0.01, focus_depth: 0.0}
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
