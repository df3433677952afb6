// A readable plain-text form of Poisson series, e.g.
//   1/2*J^2*omega - 3/4*beta*cE^2*cos(2*theta + 2*phi)
// (factors in the order of the symbol set, powers of sines reduced by the normal form).
// Terms appear in the canonical order, so the text is deterministic.
#pragma once

#include <string>

#include "deprit/kernel/series.hpp"

namespace deprit {

std::string to_text(const Series& f);

}  // namespace deprit
