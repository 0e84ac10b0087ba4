#pragma once
/// Small numeric predicates the settings validators share.

#include <cmath>

namespace hg {

/// > 0 and finite: what a limit, period or step has to be.
inline bool positiveFinite(double value) { return value > 0.0 && std::isfinite(value); }

}  // namespace hg
