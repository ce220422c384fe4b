#include "microsteer/sim/CameraResponse.h"

#include <cmath>

namespace microsteer::sim {

CameraResponse cameraResponse(const SimulationSettings& s) {
    CameraResponse r;
    r.bit_depth = s.camera_bit_depth;
    r.max_value = static_cast<float>(std::ldexp(1.0, s.camera_bit_depth) - 1.0);
    const double out_per_DN = r.max_value / 255.0;
    r.output_per_DN = static_cast<float>(out_per_DN);
    const double s2 = s.noise_scale * s.noise_scale;
    if (s.camera_full_well_e > 0.0) {
        // Full scale (255 DN of light) fills the well: N_e = full_well * DN / 255. Poisson
        // shot noise has variance N_e, read noise adds r^2; both in e-, divided by gain^2.
        r.gain_e_per_ADU = s.camera_full_well_e / r.max_value;
        const double g2 = r.gain_e_per_ADU * r.gain_e_per_ADU;
        r.variance_per_DN = static_cast<float>(s2 * s.camera_full_well_e / 255.0 / g2);
        r.variance_floor =
            static_cast<float>(s2 * s.camera_read_noise_e * s.camera_read_noise_e / g2);
    } else {
        // Grey-level model: shot variance proportional to the signal, set so that the
        // background shows shot_noise_DN_at_background rms; read noise constant.
        const double o2 = out_per_DN * out_per_DN;
        r.variance_per_DN =
            static_cast<float>(s2 * s.shot_noise_DN_at_background * s.shot_noise_DN_at_background /
                               s.background_DN * o2);
        r.variance_floor = static_cast<float>(s2 * s.read_noise_DN * s.read_noise_DN * o2);
    }
    return r;
}

}  // namespace microsteer::sim
