// tests/support/approx.hpp: relative comparisons for the tests. doctest::Approx's tolerance is
// epsilon * (scale + max(|a|, |b|)) with scale = 1 by default: for the SI magnitudes of particles
// (overlaps of 1e-7 m, forces of 1e-9 N) it accepts almost anything. tms_test::rel(x).epsilon(e)
// sets the scale to 0, so the tolerance is e relative to the larger of the two.
#pragma once

#include <doctest/doctest.h>

namespace tms_test {

inline doctest::Approx rel(double value) { return doctest::Approx(value).scale(0.0); }

}  // namespace tms_test
