#pragma once
// Hydrodynamics of a sphere of radius a whose centre is a height h above a plane no-slip wall
// (the coverslip): each factor is the drag near the wall divided by the bulk (Stokes) drag, so
// the diffusion coefficient near the wall is the bulk one divided by the same factor. All take
// the gap delta = h - a as a fraction of the radius. docs/simulation.md ("Near the wall")
// gives the formulas, their sources and ranges.

namespace microsteer::sim {

struct SimulationSettings;

// Translation parallel to the wall. Below the cross-over: Goldman, Cox & Brenner (1967), the
// lubrication limit -(8/15) ln(delta/a) + 0.9588 (delta/a < ~0.1); above: Faxen's series
// 1 / (1 - 9/16 x + 1/8 x^3 - 45/256 x^4 - 1/16 x^5), x = a/h. The larger of the two, so the
// factor is continuous (they cross at h/a = 1.03). delta/a must be > 0.
double parallelTranslationDragFactor(double gap_over_radius);

// Rotation about an axis parallel to the wall. Goldman, Cox & Brenner (1967) near contact,
// -(2/5) ln(delta/a) + 0.3817, and the far field 1 / (1 - 5/16 x^3); the larger (they cross
// at h/a = 1.10, where they differ by 0.3 %). delta/a must be > 0.
double parallelAxisRotationDragFactor(double gap_over_radius);

// Rotation about the wall normal (the heading of a swimmer that moves along the wall):
// Jeffery's (1915) exact series sum_{n>=1} (sinh xi / sinh n xi)^3, cosh xi = h/a. Tends to
// zeta(3) = 1.202 at contact and to 1 / (1 - x^3 / 8) far away. delta/a >= 0.
double normalAxisRotationDragFactor(double gap_over_radius);

// Mean height of the gap of a sedimented sphere above the wall: the gravitational length
// kT / (m_b g) of the barometric (Boltzmann) distribution, with m_b its buoyant mass.
double sedimentationLength_um(double buoyant_mass_kg, double temperature_C);

// The buoyant mass of a bead of the settings' density, with (capped) or without the Ni + Pt cap
// (t0 cos(theta) films: pi a^2 t0 of each metal).
double buoyantMass_kg(const SimulationSettings& s, double radius_um, bool capped);

// The gap over the radius that the world uses: settings.wall_gap_um if set, else the
// sedimentation length of this bead.
double wallGapOverRadius(const SimulationSettings& s, double radius_um, bool capped);

}  // namespace microsteer::sim
