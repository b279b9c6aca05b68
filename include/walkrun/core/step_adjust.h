#pragma once
/// @file
/// Step adjustment in walking (issue 18, item 2): when the measured DCM has left its reference, the footstep the
/// swinging foot is about to land on moves by the DCM error predicted at its touchdown, within kinematic limits, so
/// that the DCM's offset to the new foothold at touchdown is the planned one again.
///
/// **Law** (docs/replanning.md derives it). In walking the DCM obeys ξ̇ = (ξ − v)/b (3.7) with the VRP v. If the VRP
/// keeps to its plan v_ref(t), the error e = ξ − ξ_ref obeys ė = e/b, so the error at the swing's touchdown T is
///   e_T = e(t) · exp((T − t)/b),
/// and the measured DCM is capturable only by moving VRPs that come after t. The plan's DCM at t is affine in the
/// footholds (the global system of 5.2 is linear): moving the landing footstep by Δ moves ξ_ref(t) by g Δ, with one
/// gain g that the planner itself gives (one plan with the footstep moved 1 m). The footstep moves by Δ = e(t)/g, so
/// that the adjusted plan's DCM at t is the measured one and the replan (Replanner::replan from the measured state, on
/// the adjusted scenario) leaves the VRPs where the plan had them. Were the later footholds moved along, (3.24) would
/// give g = exp(−(T − t)/b) and Δ = e_T, the capture-point rule; they stay, so g is smaller.
///
/// **Running** (follow_focus()). A replan in a running stance or flight moves one free target, the focus point of the
/// next stance (replan.h): the global solve puts the next leg force's focus where the measured state needs it, with
/// every later stance's consequence included. A middle stance's focus lies `focus_depth` below its sole centre
/// (timeline.h), so the foothold that keeps that geometry is the replanned focus itself, horizontally: the next
/// footstep moves there (the same limits, measured from the current or last stance foot). Left as planned: the
/// footstep of the run-to-walk stance, whose focus is the next walk's first VRP waypoint. Where a limit holds the
/// footstep short of the focus, the next middle stance's duration adapts (adapt_stance_timing()).
///
/// **Limits.** The total shift from the nominal footstep is at most `max_shift` (`max_shift_backward` against the
/// direction of travel, `max_shift_outward` away from the stance foot, blended between); the new foothold keeps at least
/// `min_width` sideways from the stance sole's centre line (toward the swinging foot's side, in the stance sole's
/// frame: the legs never cross) and at most `max_reach` horizontally from the stance sole centre (in running from the
/// current or last stance sole); no move shorter than `min_move`, none in the time windows of the options.
///
/// **Timing** (adapt_timing()). Where the foothold is held by a limit the error it cannot remove grows by
/// exp((T − t)/b) until the touchdown T: the touchdown comes earlier instead. Of the swing's touchdowns T' in
/// [max(t₀ + min_single_support, t + min_retimed_time_left), T] (t₀ its lift-off) the one whose predicted touchdown
/// error, measured against the plan of the scenario retimed to T',
///   e_T(T') = (ξ(t) − ξ_ref(t; T')) · exp((T' − t)/b),
/// is least — the quantity the footstep law answers, with the same growth — replaces T when it is at least
/// `deadband` below e_T(T). Only the swing in progress is retimed (its footstep's `single_support`); every later
/// phase keeps its duration and comes earlier by T − T'. Walks only; running stances keep their timing. Not for a
/// robot behind its plan (the DCM's or CoM's error against the step's direction of travel larger than sideways): the
/// earlier touchdown moves every later event earlier and leaves it less time to catch up, which e_T does not see.
///
/// **Carrying** (carry()). At a walking touchdown the landed footstep's shift carries into every later footstep: the
/// path moves with the robot, and later shifts are measured from it. The walk-to-run swing's landing is placed by
/// the law like a walking one, and its shift is carried too.
///
/// **With replanning** (adjust(followed, unreplanned, state)): the footstep moves only when the replanned eCMP
/// would leave the stance sole; the error is then measured against the plan without replans.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "walkrun/core/plan.h"
#include "walkrun/core/planner.h"
#include "walkrun/core/replan.h"
#include "walkrun/core/scenario.h"

namespace walkrun {

/// Options of StepAdjuster (adjust_next_footstep()) (plain struct; the defaults fit thesis.yaml's robot: 0.2 m nominal width,
/// 0.3–0.45 m steps, a 0.96 m leg).
struct StepAdjustmentOptions {
  double deadband = 0.01;       ///< predicted touchdown DCM errors |e_T| at most this move nothing (m)
  double max_shift = 0.25;      ///< the largest horizontal move of a footstep from its nominal position (m)
  /// The largest move straight back against the direction of travel (m; the nominal swing's, lift-off foothold to
  /// landing), blended with max_shift by the move's direction: cap = max_shift + max((max_shift_backward − max_shift)
  /// · max(0, −cos θ), (max_shift_outward − max_shift) · max(0, sin φ)), θ the angle between the move and the
  /// direction of travel, φ the move's direction in the stance sole's frame measured from its heading toward the
  /// swinging foot's side (sin φ = 1 straight away from the stance foot). A shorter step asks no more reach
  /// of the legs; a longer one does, and 0.40 in every direction cost the forward push (thesis.yaml, mid single
  /// support: 1.13 → 0.92 m g; backward 0.54 → 0.72). Measured in docs/replanning.md, "Carrying the shift".
  double max_shift_backward = 0.40;
  /// The largest move straight away from the stance foot, toward the swinging foot's side (m; blended as above); the
  /// default, max_shift's 0.25, leaves the cap as it was before this option. A wider step is the answer to a push
  /// toward the stance foot's side in its single support (the swinging foot cannot cross, so the next outer footstep
  /// must land beyond the DCM), and asks little of the legs' range (0.6 m more than the 0.2 m width puts each foot
  /// 0.3 m beside its hip, 20° of hip roll of the URDF's 29°), but the recoveries it adds lean on the joint stops.
  /// Measured on thesis.yaml with 0.6 and max_reach 0.8 (docs/simulation.md, "Measured": the robustness scan of its
  /// 32 closed-loop cells with both): survival as no fall gains in 11 cells (walking single support outward
  /// 0.30 → 0.33 m g, inward 0.52 → 0.73) and loses in 7 (double support forward-inward 0.64 → 0.48); survival that
  /// also asks every stop to carry at most its joint's effort gains in none and loses in 5 (double support
  /// backward-inward 0.53 → 0.25, running stance forward 0.45 → 0.30). With 0.35 (max_reach 0.65): inward 0.52 →
  /// 0.77 as no fall (7 cells gain, 3 lose), none gains with the stops held (2 lose), its F* on the left hip roll's
  /// stop with 1.79 kN m. With the torso's roll held (WholeBodyControllerOptions::weight_torso_roll) and 0.45: walking
  /// single support outward 0.375 m g as no fall (2.23 × the open loop), but with the stops held 0.27 and inward
  /// 0.38 (0.30 and 0.67 at 0.25). The gains are recoveries no robot's stops would carry, so the default stays.
  double max_shift_outward = 0.25;
  double max_reach = 0.65;      ///< the largest horizontal distance of the new foothold from the stance sole (m)
  double min_width = 0.12;      ///< the smallest sideways distance from the stance sole's centre line (m)
  /// Walking: the landing foothold within R = robot.leg_length − this of the swing hip (hip_half_width beside the CoM
  /// predicted at its touchdown, predicted_com(); `walkrun verify`'s swing reach, |x − sole| ≤ leg_length, from the
  /// hip and with a margin), so horizontally at most √(R² − Δz²) from it, Δz the CoM's height above the foothold; the
  /// touchdowns step timing tries are held to it too. The horizontal limits above are the stance sole's; this is the
  /// swing leg's. In simulation (thesis.yaml, the joint stops on) a swing knee reached its straight stop with the CoM
  /// 0.94 m from the sole, short of 0.96: the CoM is no hip, and the torso bows. Measured with `--push 1.82,F,0,0,0.1` (docs/replanning.md, "The swing leg's
  /// reach"): without this limit 700 N landed the straightened leg with a 14 kN impact and 5.7 kN m on the knee's
  /// stop; with it 3.9 kN and 84 N m (an ankle's, as unpushed). 0.06 m: with a first version (the foothold moved
  /// toward the CoM, measured from the CoM) 0.03 m landed 700 N as without the limit and 0.09 m fell.
  double leg_reach_margin = 0.06;
  bool limit_leg_reach = true;  ///< false: no leg reach limit (the stance sole's limits only)
  /// The swing leg's hip beside the CoM (m), toward its side of the stance sole's heading: the reach is measured
  /// from there (the Toro-like model's hip joints are 0.1 m to each side of the pelvis): from the CoM, the reach of a
  /// foot stepping out on its own side was stricter than the leg's.
  double hip_half_width = 0.10;
  double min_time_left = 0.10;  ///< no adjustment later than this before the touchdown (s): the swing must follow
  /// No adjustment earlier than this after the lift-off (s): the stance change's transient. In thesis.yaml's
  /// unpushed closed loop the measured DCM swings by a few mm in the first 30 ms of every single support (the
  /// lifting foot's contact force fades out, contact_fade), which the small early gain g turns into foothold jumps
  /// of 2–4 cm back and forth (30 adjustments, all within 30 ms of a lift-off); 0.05 s leaves them out, and a push
  /// in that window is answered 0.05 s later, with ≥ 0.45 s of the 0.6 s swing left.
  double min_time_after_liftoff = 0.05;
  /// Running (follow_focus): no move later than this before the touchdown (s); the running swing is faster (a
  /// 0.18 s flight in thesis.yaml).
  double running_min_time_left = 0.05;
  /// A move that would put the footstep less than this from where the plan has it already is left out (m). Where a
  /// limit holds the footstep (on a stone: its 3 cm margin) the DCM error it could not remove stays above the
  /// deadband, and without this the clamped foothold jumped around its limit every few ms following the error's
  /// noise (thesis.yaml with a floor error, 2026-12-18: the shift's direction turning through 180° in 30 ms).
  double min_move = 0.01;
  /// Per footstep, in the scenario's order (sequence by sequence, footstep by footstep), the largest horizontal move
  /// from its nominal position (m, ≥ 0), below max_shift where a footstep has less room (its own stone); empty:
  /// max_shift for every footstep. The simulation fills it from the stones under the footholds (the stone's margin
  /// around its sole), so that a tight stone limits its own footstep only.
  std::vector<double> footstep_max_shift{};
  /// Step timing: whether a closed loop (the simulation's, SimulationOptions::step_adjustment) retimes swings by
  /// adapt_timing(); the StepAdjuster's own methods ignore it.
  bool adapt_timing = true;
  /// Stance timing: whether that closed loop also retimes running stances by adapt_stance_timing() (with
  /// adapt_timing on).
  bool adapt_stance_timing = true;
  /// Step timing (adapt_timing()): the shortest single support a retimed swing may have, lift-off to touchdown (s).
  /// A design choice, not a derived bound: 58 % of thesis.yaml's 0.6 s T_SS (docs/replanning.md measures its effect).
  double min_single_support = 0.35;
  /// Step timing: a retimed touchdown lies at least this after the measurement (s), so that the swing foot can be
  /// handed over to its new track (the simulation's foot blend) and still land on it; min_time_left + 0.05 s.
  double min_retimed_time_left = 0.15;
  /// Step timing: a retime by less than this is left out (s): the 1 ms tick's resolution of the swing is far finer,
  /// but each retime costs a Replanner of the retimed scenario (≈ 0.7 ms, docs/performance.md).
  double min_retime = 0.01;
  /// Carry a landed walking footstep's shift into every later footstep (carry()): the rest of the path translates
  /// with the robot instead of waiting where it was. Off on stones, where every foothold stays on its own.
  bool carry_shift = true;
  /// Stance timing (adapt_stance_timing()): the range of a retimed running stance's T_s (s). Around thesis.yaml's
  /// 0.12 s; the torque study (docs/simulation.md) ran 0.12–0.25 s, and a shorter stance than 0.1 s needs a larger
  /// peak force than the 3.8 m g it measured at 0.12 s.
  double min_stance = 0.10;
  double max_stance = 0.20;  ///< (s)
};

/// One retimed running stance (StepAdjuster::adapt_stance_timing()).
struct StanceTiming {
  std::size_t sequence = 0;       ///< the footstep the stance stands on: scenario.sequences[sequence]
  std::size_t footstep = 0;       ///<   .footsteps[footstep]
  double touchdown = 0.0;         ///< the stance's touchdown (s), unchanged
  double previous_stance = 0.0;   ///< T_s before (s)
  double stance = 0.0;            ///< T_s after (s): the footstep's new `stance`; later events move by the difference
  /// Horizontal distance of the replanned focus from the nearest foothold the limits allow, T_s kept (m).
  double focus_offset_before = 0.0;
  double focus_offset = 0.0;  ///< the same with the new T_s (m)
  int replanners = 0;                ///< Replanners of retimed scenarios built to find it
};

/// One retimed swing (StepAdjuster::adapt_timing()).
struct StepTiming {
  std::size_t sequence = 0;           ///< the footstep the swing lands on: scenario.sequences[sequence]
  std::size_t footstep = 0;           ///<   .footsteps[footstep]
  double liftoff = 0.0;               ///< t₀, the swing's lift-off (s), unchanged
  double previous_touchdown = 0.0;    ///< T before the retime (s)
  double touchdown = 0.0;             ///< T' (s)
  /// The footstep's new `single_support` (s): its old one less T − T' (T' − t₀ but where the swing is shorter than
  /// its T_SS, the first of a walk after a run).
  double single_support = 0.0;
  double predicted_error_before = 0.0;  ///< |e_T(T)| (m)
  double predicted_error = 0.0;         ///< |e_T(T')| (m)
  int plans = 0;                        ///< plans of retimed scenarios made to find T'
};

/// A landed footstep's shift carried into the later footsteps (StepAdjuster::carry()).
struct CarriedShift {
  std::size_t sequence = 0;  ///< the landed footstep: scenario.sequences[sequence]
  std::size_t footstep = 0;  ///<   .footsteps[footstep]
  double touchdown = 0.0;    ///< its touchdown (s)
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  ///< its move from the nominal foothold (m, world x/y)
};

/// Moves every footstep after `c`'s (in the scenario's order, across sequences) by c.shift, horizontally.
void carry_into_later_footsteps(Scenario& scenario, const CarriedShift& c);

/// One adjusted footstep.
struct StepAdjustment {
  Scenario scenario;                                 ///< the nominal scenario with this footstep moved
  std::size_t sequence = 0;                          ///< the moved footstep: scenario.sequences[sequence]
  std::size_t footstep = 0;                          ///<   .footsteps[footstep]
  double touchdown = 0.0;                            ///< T: the plan time its swing lands (s)
  /// Walking: e_T (m, world x/y). Running: the replanned focus's horizontal offset from the current foothold (m).
  Eigen::Vector2d predicted_error = Eigen::Vector2d::Zero();
  /// Walking: g = ∂ξ_ref(t)/∂(this footstep), from the planner (dimensionless, the same for x and y). Running: 1.
  double gain = 0.0;
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  ///< the applied move from the nominal footstep, clamped (m)
  bool clamped = false;                              ///< a limit cut the wanted shift
  /// The share s ∈ [0, 1] of the full move e(t)/g taken: 1 in adjust(plan, state); with replanning the least that
  /// brings the replanned end eCMP onto the sole's edge (StepAdjuster::edge_fraction()).
  double fraction = 1.0;
};

/// The CoM predicted at plan time `at` from the measured state while the VRP follows `plan` (m, world): the linear
/// inverted pendulum's error dynamics of (3.1) and (3.7) about the plan, x = x_ref + x̃ with the DCM error
/// ξ̃ = x̃ + b dx̃/dt growing as dξ̃/dt = ξ̃/b, so that dx̃/dt = (ξ̃ − x̃)/b and x̃(at) = x̃(t) e^{−σ} + ξ̃(t) sinh σ,
/// σ = (at − t)/b (in all three axes: (3.7) is the 3D DCM's).
/// @param at a plan time ≥ state.time (s)
/// @throws std::invalid_argument if `at` or the state is not finite or `at` < state.time
[[nodiscard]] Eigen::Vector3d predicted_com(const Plan& plan, const MeasuredState& state, double at);

/// Step adjustment against one nominal scenario, with the planner's gains cached (Pinocchio's Model/Data split: the
/// scenario's swings, their footsteps and the nominal plan are read once; the gain plan of a footstep is made the first
/// time that footstep is adjusted). Not thread-safe: adjust() fills the cache.
class StepAdjuster {
 public:
  /// @param nominal the scenario as first planned; shifts are measured from its footsteps
  /// @throws std::invalid_argument if an option is not positive (deadband, min_time_left: non-negative) and finite,
  ///         or footstep_max_shift is neither empty nor one non-negative finite length per footstep
  /// @throws ScenarioError, PlanningError as make_plan(nominal)
  explicit StepAdjuster(const Scenario& nominal, const StepAdjustmentOptions& options = {});

  /// The footstep the swinging foot lands on next, moved so that the DCM error predicted at its touchdown is
  /// compensated (the law above), or nothing.
  /// @param plan the reference being followed (nominal or replanned; its footholds may already be shifted): its
  ///        DCM ξ_ref(t) and its swings
  /// @param state the measured CoM state; ξ = x + b ẋ (3.1)
  /// @return nothing when state.time is not in a walking single support, is less than `min_time_left` before the
  ///         touchdown or `min_time_after_liftoff` after the lift-off, or |e_T| ≤ deadband; otherwise the adjustment (shift = the plan's current shift + e(t)/g,
  ///         clamped). The first adjustment of a footstep costs one plan of the scenario (make_plan), later ones
  ///         three plan evaluations.
  /// @throws std::invalid_argument if state is not finite or state.time is outside the plan, or the plan's swings do
  ///         not match the scenario's footsteps (count, touchdown times)
  [[nodiscard]] std::optional<StepAdjustment> adjust(const Plan& plan, const MeasuredState& state);

  /// Step adjustment in a closed loop that also replans (issue 18, item 2: the footsteps adapt "when the measured
  /// DCM cannot be brought back within the current support (the eCMP would leave the support polygon)"). A replan
  /// from the measured state matches the DCM by moving the current phase's end VRP (replan.h); while that VRP's
  /// eCMP stays on the stance sole the robot can realise it and nothing moves. Once the followed reference asks for
  /// an eCMP off the sole, the footstep moves by the law above with the error measured against `unreplanned` — the
  /// plan with the footsteps moved so far and the VRPs where the planner put them — so that the move answers the
  /// whole error, not the part the replans have not yet pushed into the unrealisable VRP — and by the share of that
  /// move that brings the eCMP back onto the sole's edge (edge_fraction()): the sole's own range first, the least
  /// step. docs/replanning.md has the push that needed it.
  /// @param followed the reference being followed (replanned from the footsteps as they are): its eCMP on the current
  ///        single support's sole (shrunk by the plan's support margin) at `state.time` and at the phase's end decides
  /// @param unreplanned the plan of the scenario with the footsteps moved so far, without replans (its DCM ξ_ref(t)
  ///        and its swings, as `plan` in adjust(plan, state))
  /// @param state the measured CoM state
  /// @return nothing when `followed`'s eCMP stays on the sole, otherwise as adjust(unreplanned, state) with the move
  ///         scaled by StepAdjustment::fraction before the limits
  /// @throws std::invalid_argument as adjust(plan, state), for either plan
  [[nodiscard]] std::optional<StepAdjustment> adjust(const Plan& followed, const Plan& unreplanned,
                                                     const MeasuredState& state);

  /// Whether `plan`'s eCMP leaves the stance sole of the walking single support at `time` between `time` and that
  /// phase's end (the test of adjust(followed, unreplanned, state)); false outside a walking single support. Within a
  /// walking phase the VRP is linear in time (3.6), so its two ends bound it.
  /// @param plan a plan; @param time (s) on its clock
  /// @throws std::invalid_argument if time is not finite
  [[nodiscard]] static bool ecmp_leaves_sole(const Plan& plan, double time);

  /// The share s ∈ [0, 1] of the full move Δ = e(t)/g that puts the replanned end eCMP of the walking single
  /// support at `time` on its sole's edge (shrunk by the support margin). The replanned end VRP is affine in the move,
  /// v(s Δ) = v₀ + s (v_p − v₀), with v₀ `followed`'s (the footsteps kept) and v_p `unreplanned`'s (where the full
  /// move leaves it): s is where that segment enters the sole. 0 when v₀ is on the sole; 1 outside a walking single
  /// support or when v_p itself is off the sole.
  /// @param followed, unreplanned as in adjust(followed, unreplanned, state); @param time (s) on their clock
  [[nodiscard]] static double edge_fraction(const Plan& followed, const Plan& unreplanned, double time);

  /// Running: the footstep of the next middle stance moved under the focus that the replanner's last replan gave it
  /// (the law above, **Running**), or nothing.
  /// @param replanner a Replanner of the scenario with the footsteps moved so far, whose last replan() was from
  ///        `state`: its solution() holds the replanned focus
  /// @param plan that replan's plan (its swings: the current footholds)
  /// @return nothing when state.time is not in a running stance or flight followed by a middle stance, is less than
  ///         `running_min_time_left` before that stance's touchdown, or the focus is at most `deadband` from the
  ///         current foothold; otherwise the adjustment (clamped as in walking)
  /// @throws std::invalid_argument as adjust(), or if the replanner's plan is not this scenario's (phase count)
  [[nodiscard]] std::optional<StepAdjustment> follow_focus(const Replanner& replanner, const Plan& plan,
                                                           const MeasuredState& state);

  /// The swing in progress retimed (the law above, **Timing**), or nothing.
  /// @param adjusted the scenario as followed: the nominal one with the footsteps moved so far and the swings retimed
  ///        so far (retime()); its timing must be this StepAdjuster's
  /// @param state the measured CoM state
  /// @return nothing when state.time is not in a walking single support with a swing or is less than
  ///         `min_time_after_liftoff` after its lift-off (the footstep law's window), the DCM error points backward
  ///         (the law above), the touchdown cannot come
  ///         `min_retime` earlier within the bounds, or no touchdown gains `deadband`; otherwise the retime. It costs
  ///         14 plans of `adjusted` at most (make_plan; thesis.yaml: 78 µs each, 1.12 ms a check).
  /// @throws std::invalid_argument if state is not finite or state.time is outside the plan, or `adjusted` has another
  ///         number of footsteps or another timing than this StepAdjuster's
  /// @throws ScenarioError, PlanningError as make_plan(adjusted)
  [[nodiscard]] std::optional<StepTiming> adapt_timing(const Scenario& adjusted, const MeasuredState& state) const;

  /// Running: the next middle stance retimed so that the focus a replan from `state` gives it comes nearest the
  /// foothold the limits allow under it, or nothing. Where a limit holds the footstep (follow_focus clamped), the
  /// next leg force must pivot about a point off its sole; the stance's duration is the other handle on its takeoff
  /// (4.29). For each T_s' of 6 on [min_stance, max_stance] the scenario is retimed, a Replanner built on it and
  /// replanned from `state`: its focus f (a free target, whatever the foothold) against the foothold follow_focus
  /// would give it, |f − limited(f)|. The least is taken if it is at least `deadband` below that of T_s kept. The
  /// vertical plan's forward recursion (5.1) leaves every phase before that stance as it was.
  /// @param adjusted the scenario as followed (footsteps moved and swings or stances retimed so far; its timing this
  ///        StepAdjuster's)
  /// @param state the measured CoM state, in a running stance or flight followed by a middle stance at least
  ///        `running_min_time_left` away; otherwise nothing
  /// @return the retime; it costs 7 Replanners of `adjusted` (thesis.yaml: ≈ 0.7 ms each, docs/performance.md)
  /// @throws std::invalid_argument as adapt_timing()
  [[nodiscard]] std::optional<StanceTiming> adapt_stance_timing(const Scenario& adjusted,
                                                                const MeasuredState& state) const;

  /// Takes a stance retime over, as retime(const StepTiming&) for a swing.
  /// @throws std::invalid_argument if the footstep is not one of the scenario's running footsteps
  /// @throws ScenarioError, PlanningError as make_plan of the retimed nominal scenario; the StepAdjuster is then
  ///         unchanged
  void retime(const StanceTiming& timing);

  /// Takes a retime over: the nominal scenario's footstep gets the new `single_support`, and its plan, the swings and
  /// the gain plans are re-made (the gains depend on the timing). Shifts stay measured from the nominal positions.
  /// @throws std::invalid_argument if the footstep is not one of the scenario's walking footsteps or the single
  ///         support not positive
  /// @throws ScenarioError, PlanningError as make_plan of the retimed nominal scenario; the StepAdjuster is then
  ///         unchanged
  void retime(const StepTiming& timing);

  /// The shift to carry at `touchdown` (options().carry_shift): that of the walking footstep landing there, or of the
  /// walk-to-run swing's (a run's first footstep after a walk), from its nominal foothold to where `adjusted` has it.
  /// carry() takes it over. Those landings only: at a walking touchdown no later footstep's swing has lifted off (the
  /// double support follows); at the walk-to-run one the other foot is in the air, toward the next footstep, whose
  /// move the caller's swing has to take over (the simulation blends it onto its new track). Later running landings
  /// are not carried (docs/replanning.md, "Carrying the shift").
  /// @param adjusted the scenario as followed (footsteps moved and swings retimed so far)
  /// @param touchdown (s) a touchdown of this StepAdjuster's landings (1e-9 s)
  /// @return nothing when the option is off, no landing is at `touchdown`, it is neither a walking footstep's nor
  ///         the walk-to-run one's, or its footstep did not move; otherwise the shift
  /// @throws std::invalid_argument if `adjusted` has another number of sequences or footsteps than the nominal one
  [[nodiscard]] std::optional<CarriedShift> carried_shift(const Scenario& adjusted, double touchdown) const;

  /// Takes a carried shift over: the footstep's nominal foothold moves by c.shift, and every later footstep's
  /// (carry_into_later_footsteps), so that later shifts, their limits and the step timing's behind-plan test are
  /// measured from the path as it now lies; the nominal plan and the gain plans are made again. The caller moves
  /// its own scenario's later footsteps by the same shift.
  /// @throws std::invalid_argument if c is not a footstep of the scenario
  /// @throws ScenarioError, PlanningError as make_plan of the carried nominal scenario; the StepAdjuster is then
  ///         unchanged
  void carry(const CarriedShift& c);

  /// The scenario shifts are measured from.
  [[nodiscard]] const Scenario& nominal() const { return nominal_; }
  /// The options.
  [[nodiscard]] const StepAdjustmentOptions& options() const { return options_; }
  /// Gain plans made so far (one per footstep adjusted at least once).
  [[nodiscard]] std::size_t gain_plans() const;

 private:
  /// One swing of the nominal plan: it lands on footstep `footstep` of sequence `sequence`, the k-th footstep of
  /// the scenario when it is the k-th touchdown.
  struct Landing {
    double liftoff = 0.0, touchdown = 0.0;  ///< (s)
    bool left = false;                      ///< the left foot swings
    std::size_t swing = 0;                  ///< index into that foot's FootTrack::swings()
    std::size_t sequence = 0, footstep = 0;
  };
  Scenario nominal_;
  StepAdjustmentOptions options_;
  Plan nominal_plan_;
  std::vector<Landing> landings_;               ///< by touchdown time
  std::vector<std::optional<Plan>> unit_plans_;  ///< per landing: the footstep moved 1 m along x, when made

  /// The direction of travel of a landing's swing: the nominal plan's lift-off foothold to landing, horizontally (m;
  /// the step timing's behind-plan test and the backward shift cap).
  [[nodiscard]] Eigen::Vector2d travel(const Landing& landing) const;
  /// The landing at `touchdown` (s, within 1e-9 s), or nullptr.
  [[nodiscard]] const Landing* landing_at(double touchdown) const;
  /// adjust(plan, state), with the move scaled by edge_fraction(*followed, plan, t) when `followed` is given.
  [[nodiscard]] std::optional<StepAdjustment> adjust_impl(const Plan& plan, const MeasuredState& state,
                                                          const Plan* followed);
  /// The next stance of a run after the running stance or flight at `t`, when it is a middle one (another stance of
  /// the run follows): the phase at t, that stance's phase, and its place among the runs and their stances (the
  /// indices of GlobalSystem::focus_targets).
  struct NextStance {
    std::size_t phase = 0, next = 0, run = 0, stance = 0;
  };
  [[nodiscard]] std::optional<NextStance> next_middle_stance(const Plan& plan, double t) const;
  /// The plan of `adjusted`, checked to have this StepAdjuster's touchdowns (adapt_timing's and
  /// adapt_stance_timing's first step).
  [[nodiscard]] Plan timed_like_this(const Scenario& adjusted, const char* who) const;
  /// Both retime()s' first step: the nominal scenario, to be retimed at footstep `footstep` of sequence `sequence`.
  /// @throws std::invalid_argument unless that is a footstep of a sequence of `gait` and `duration` (s) positive
  [[nodiscard]] Scenario retimable(std::size_t sequence, std::size_t footstep, Gait gait, double duration) const;
  /// Both retime()s' last step: the nominal scenario becomes `retimed` (its positions the nominal ones), with its
  /// plan, landings and no gain plans; unchanged if make_plan(retimed) throws.
  void adopt_timing(Scenario retimed);
  /// The landings of `plan` (its swings by touchdown time) with the scenario's footsteps.
  [[nodiscard]] static std::vector<Landing> landings_of(const Scenario& scenario, const Plan& plan);
  /// Checks the state and the plan's swings against the landings (adjust's and follow_focus's first step).
  void check(const Plan& plan, const MeasuredState& state, const char* who) const;
  /// The shift that puts the landing's footstep at `wanted` (world x/y), within the limits around the stance sole
  /// `stance` (world position and yaw): StepAdjustment::shift, and whether a limit cut it.
  [[nodiscard]] std::pair<Eigen::Vector2d, bool> limited_shift(const Landing& landing, const Eigen::Vector2d& wanted,
                                                               const Eigen::Vector2d& stance, double stance_yaw) const;
};

/// One-shot step adjustment: StepAdjuster(nominal, options).adjust(plan, state) (two plans of the scenario when it
/// adjusts; a closed loop keeps one StepAdjuster instead).
/// @throws as StepAdjuster::StepAdjuster and StepAdjuster::adjust
[[nodiscard]] std::optional<StepAdjustment> adjust_next_footstep(const Scenario& nominal, const Plan& plan,
                                                                 const MeasuredState& state,
                                                                 const StepAdjustmentOptions& options = {});

}  // namespace walkrun
