// The calibrated muscle peak force of the digital trout (docs/COUPLING.md, "Calibration of f0").
//
// f0 is the one model parameter SPEC §4 leaves to calibration. It is calibrated as one specific
// stress σ: every myomere gets f0_i = σ · A_i (A_i its muscle cross-section, body::Model), so
// that the force follows the anatomy like the body's stiffness does — a uniform f0 bends only
// the thin, soft tail (the joint stiffness falls 100× from the head to the tail) and gives a
// standing wave instead of a travelling one (COUPLING.md). The episode applies σ unless the
// study's `model` sets `muscles/stress_pa` or a uniform `muscles/f0_n` itself. One calibration for
// the model, not per point. The target is a trout beating its tail at the pattern's frequency:
// with 60-41-220 (TBC 0.5 s, 2 Hz) a 10 cm rainbow trout swims at ~0.40 BL/s with a peak-to-peak
// tail excursion of ~0.20 L (0.15–0.25 L in steady swimming; Webb, Kostecki & Stevens 1984,
// J. Exp. Biol. 109, 77; Bainbridge 1958, J. Exp. Biol. 35, 109), so St = f A / U ≈ 2 × 0.02 /
// 0.04 ≈ 1.0. The St band 0.2–0.4 of cruising fish (Taylor, Nudds & Thomas 2003, Nature 425,
// 707) belongs to faster swimming (several BL/s at ~0.2 L); at 2 Hz a trout is slow and its St
// near 1. The method, the runs and their result are in docs/COUPLING.md.
//
// That target is met by the calibrated trout, studies/models/trout_calibrated.json (σ = 2.2 kPa,
// a passive caudal region, a spine of 0.1 × the whole-section stiffness) in the neutrally
// buoyant, strongly coupled episode with 0.6.0's forcing (8 IB iterations from zero): 60-41-220
// cruises at 0.39 BL/s, St 0.98, tail excursion 0.19 L, λ 1.06 L (a 10 cm trout at 2 Hz: 0.40
// BL/s, St ≈ 1.0, 0.20 L, 0.97 L; Webb et al. 1984), though it turns by 38° in 10 s. It departs
// from SPEC's unit-depth slab and myomere layout, so the defaults below stay SPEC's: on the slab
// a fish from rest approaches its cruise with τ ≈ 16 s and cannot reach it in a 10 s episode
// (COUPLING.md, "The calibrated trout"). Like σ it holds at kCalibrationResolutionLu only and
// absorbs the discretisation error there (COUPLING.md, "The calibration with the 0.6.0 forcing"
// and "Resolution and step study of the calibrated trout").
#pragma once

namespace fsi {

// the specific muscle stress [Pa] of SPEC's default body on SPEC's 1 mm slab: f0_i = σ A_i, 0.18 N
// (myomere 0) ... 0.012 N (myomere 6), calibrated in 0.2.0 to the tail amplitude alone (A(L) 0.22 L;
// COUPLING.md, "Calibration of f0"); St cannot be matched there, since the slab fish is still
// accelerating at 10 s. The calibrated trout above sets its own σ (muscles/stress_pa 2200).
inline constexpr double kCalibratedMuscleStressPa = 5.0e3;

// the resolution [lu/L], viscosity [m²/s] and episode length [s] the calibration was done at
inline constexpr double kCalibrationResolutionLu = 100.0;
inline constexpr double kCalibrationViscosityM2S = 1.0e-6;
inline constexpr double kCalibrationDurationS = 2.0;

}  // namespace fsi
