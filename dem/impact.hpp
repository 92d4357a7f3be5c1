#pragma once
// Single binary impacts of the DEM's contacts, run by the engine itself: what one soft contact
// does to the normal and tangential contact velocity, for the rigid-body faces of that contact
// (the kinetic theory standing in for the DEM, the EDMD's matched beta_0).
#include "core/scenario.hpp"
#include "core/soft_tangential.hpp"

namespace roughgas::dem {

struct ImpactOutcome {
  double normal_restitution;      // -g_n'/g_n
  double tangential_restitution;  // -g_t'/g_t (the contact-point velocity, spins included)
};

// One sphere without spin on a sphere at rest (wall = false) or on the wall at x = 0 (wall =
// true) with the scenario's contact laws (effects that change the contact included, no body
// forces, no rolling or twisting torque), at impact angle tan psi = |g_t|/|g_n| and the
// scenario's rms relative speed sqrt(4 E_T/m). Throws std::runtime_error where the contact
// does not end as a binary impact (e near 0: the spheres stay in contact).
ImpactOutcome single_impact(const Scenario& scenario, bool wall, double tan_psi);

// beta against Walton's scaled angle chi = tan psi / (mu (1+e)(1 + 1/q)) (e the impact's own),
// from sticking to gross sliding, at the contact law's mu (at least 1e-3).
// The same values give the same object (SoftTangentialRestitution::shared).
std::shared_ptr<const SoftTangentialRestitution> tangential_restitution_curve(const Scenario& scenario, bool wall);

// The scenario for the kinetic theory: with [theory] dem_contact_face, its coulomb laws (pair
// and wall) carry their DEM contacts' beta(chi); otherwise unchanged.
Scenario with_dem_contact_face(const Scenario& scenario);

}  // namespace roughgas::dem
