#pragma once
// A rotating field in the lab firmware's own rolling-field slots (amplitude, alpha, gamma, f,
// psi), so the board generates the rotation itself instead of following a staircase of coil
// duties (docs/coils.md, "The firmware renders the rotation").
//
// The input is the waveform in coil terms (CoilWaveform_A: per host channel bias, cos and sin,
// already through the camera-to-coil frame, the inverse model and the peak limit). Divided by
// the full scale, each channel's terms are duties; the firmware's field mode drives both coils
// of a pair with one duty per axis (set2(Bx), set4(-Bx), ...), so it can play a waveform only
// if both coils of each pair carry the same duty terms, and then the per-axis duty field is
//     d(θ) = b + u cos θ + v sin θ.
// The firmware renders A (e1 cos ωt + e2 sin ωt) + a cone bias along its axis n, with e1, e2,
// n an orthonormal right-handed frame fixed by alpha and gamma: it can play d exactly only if
// u and v are perpendicular and of equal length and b lies along the axis. Anything else is
// refused with the reason, and the caller samples the field instead: we never send something
// the firmware would render differently. Pure maths, no allocation.

#include <string>

#include "microsteer/coils/SerialTransferProtocol.h"
#include "microsteer/core/CoilWaveform.h"
#include "microsteer/core/Coils.h"

namespace microsteer::coils::serialtransfer {

enum class RollingFieldRefusal : std::uint8_t {
    None,
    NotFinite,          // a term, the frequency or a full scale is not a number
    StaticField,        // frequency 0 with a rotating part: a still field, sampled
    UnequalPair,        // the two coils of a pair carry different duties
    NotACircle,         // u, v not perpendicular or not of one length (per-axis gains differ)
    BiasAcrossTheAxis,  // a bias the firmware cannot add (it only biases along its axis)
    BiasTooLarge,       // a cone bias of a duty of 1 or more along the axis
    FixedAmplitude,     // main2: its rolling field has amplitude 1 (full scale) and no slot
    ConeAboutVertical,  // a cone about ±z: the firmware divides by tan(gamma) = 0
    AboveLimit,         // what the firmware would render peaks above a coil's limit
};

// The slots, in the firmware's units (duty, rad, Hz); coil slots stay 0 (field mode).
struct RollingFieldSlots {
    float amplitude{0.0f};  // main_new only; main2's is 1 (its equations)
    float bx{0.0f}, by{0.0f}, bz{0.0f};
    float alpha_rad{0.0f};
    float gamma_rad{0.0f};
    float frequency_Hz{0.0f};
    float psi_rad{0.0f};
};

struct RollingFieldFit {
    RollingFieldRefusal refusal{RollingFieldRefusal::None};
    RollingFieldSlots slots{};
    double detail{0.0};  // the figure behind a refusal (a relative error, a duty, an amplitude)
};

// Which firmware: main_new has an amplitude slot, main2's amplitude is fixed at 1.
enum class RollingFirmware { MainNewArduino, Main2 };

// How far (relative to the rotating amplitude) the duty field may be from the firmware's exact
// form: pairs unequal, u and v not perpendicular or of unequal lengths, a bias off the axis.
// 1e-4 turns the field by at most about 0.01°.
inline constexpr double kRollingFieldTolerance = 1e-4;

// The slots that make the firmware render `waveform` (within kRollingFieldTolerance, up to the
// board's own phase), or why it cannot. `limit_A` per host channel: the firmware's rendering,
// recomputed from the float32 slots, must not peak above it (beyond float32 rounding, 1e-6).
RollingFieldFit fitRollingField(const CoilWaveform_A& waveform, const CoilCurrents_A& full_scale_A,
                                const CoilCurrents_A& limit_A, RollingFirmware firmware);

// For people: why the firmware cannot render it, and what happens instead.
std::string describeRefusal(const RollingFieldFit& fit, RollingFirmware firmware);

// The command's values: the rolling slots, everything else (coil slots, gradient, equal_field,
// f_acoustic) 0.
FieldValues valuesForRollingField(const RollingFieldSlots& slots);

// What the firmware's equations (main_new_arduino.ino lines 582-629; main2 lines 375-410)
// make of `slots` in duty units per axis (x, y, z), computed in double from the float32
// slots: a cone bias and the two vectors spanning the rotation, with the phase advancing at
// |frequency| (the sense is in the vectors). The board's phase offset is its own.
struct DutyVector {
    double x{0.0}, y{0.0}, z{0.0};  // duty units per axis (1 = full scale on that axis' pair)
};
struct RenderedDutyField {
    DutyVector bias{}, cos_part{}, sin_part{};
    double frequency_Hz{0.0};
    bool finite{true};
};
RenderedDutyField renderedDutyField(const RollingFieldSlots& slots, RollingFirmware firmware);

}  // namespace microsteer::coils::serialtransfer
