#include "microsteer/sim/NearWall.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/sim/StokesEinstein.h"

namespace microsteer::sim {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;
// Densities (CRC Handbook of Chemistry and Physics): water at 25 C, nickel, platinum.
constexpr double kWaterDensity_kg_m3 = 997.05;
constexpr double kNickelDensity_kg_m3 = 8908.0;
constexpr double kPlatinumDensity_kg_m3 = 21450.0;

}  // namespace

double parallelTranslationDragFactor(double gap_over_radius) {
    const double x = 1.0 / (1.0 + gap_over_radius);  // a / h
    const double x3 = x * x * x;
    const double faxen =
        1.0 / (1.0 - 9.0 / 16.0 * x + x3 / 8.0 - 45.0 / 256.0 * x3 * x - x3 * x * x / 16.0);
    const double lubrication = -8.0 / 15.0 * std::log(gap_over_radius) + 0.9588;
    return std::max(faxen, lubrication);
}

double parallelAxisRotationDragFactor(double gap_over_radius) {
    const double x = 1.0 / (1.0 + gap_over_radius);
    const double far = 1.0 / (1.0 - 5.0 / 16.0 * x * x * x);
    const double lubrication = -2.0 / 5.0 * std::log(gap_over_radius) + 0.3817;
    return std::max(far, lubrication);
}

double normalAxisRotationDragFactor(double gap_over_radius) {
    const double d = std::max(gap_over_radius, 0.0);
    // acosh(1 + d), written so that a gap of a few nm keeps its digits.
    const double xi = std::log1p(d + std::sqrt(d * (2.0 + d)));
    if (xi == 0.0) {
        return 1.2020569031595942;  // zeta(3): the sphere touching the wall
    }
    // Terms fall as 1/n^3 while n xi < 1 and as exp(-3 n xi) after: by n xi = 15 the rest is
    // below 1e-19 of the sum.
    const double sinh_xi = std::sinh(xi);
    const long last = std::min(2'000'000L, static_cast<long>(15.0 / xi) + 2);
    double sum = 0.0;
    for (long n = last; n >= 1; --n) {  // smallest terms first, for the rounding
        const double t = sinh_xi / std::sinh(static_cast<double>(n) * xi);
        sum += t * t * t;
    }
    return sum;
}

double sedimentationLength_um(double buoyant_mass_kg, double temperature_C) {
    const double kT = kBoltzmann_J_per_K * kelvinFromCelsius(temperature_C);
    return kT / (buoyant_mass_kg * kStandardGravity_m_s2) * 1e6;
}

double buoyantMass_kg(const SimulationSettings& s, double radius_um, bool capped) {
    const double a_m = radius_um * 1e-6;
    double mass = (s.bead_density_kg_m3 - kWaterDensity_kg_m3) * 4.0 / 3.0 * std::numbers::pi *
                  a_m * a_m * a_m;
    if (capped) {
        const double film_area_m2 = std::numbers::pi * a_m * a_m;
        mass +=
            (kNickelDensity_kg_m3 - kWaterDensity_kg_m3) * film_area_m2 * s.cap_nickel_nm * 1e-9;
        mass += (kPlatinumDensity_kg_m3 - kWaterDensity_kg_m3) * film_area_m2 * s.cap_platinum_nm *
                1e-9;
    }
    return mass;
}

double wallGapOverRadius(const SimulationSettings& s, double radius_um, bool capped) {
    if (s.wall_gap_um) {
        return *s.wall_gap_um / radius_um;
    }
    return sedimentationLength_um(buoyantMass_kg(s, radius_um, capped), s.temperature_C) /
           radius_um;
}

}  // namespace microsteer::sim
