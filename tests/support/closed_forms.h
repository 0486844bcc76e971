// Closed forms the tests check against, written once.
#pragma once

#include "medium.h"

namespace sss::test {

// Flux through r = R0 per unit source (PHYSICS.md §4.1), in long double:
// F = R0² sinh(kr')/(kr') [−d/dr(e^{−kr}/r) + e^{−kR}/sinh(kR) d/dr(sinh(kr)/r)] at R0;
// 1 at σa = 0.
long double closed_form_flux(const Medium& medium, double radius_mm);

}  // namespace sss::test
