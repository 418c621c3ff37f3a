// Roger's rational-function form of the transfer matrix (design §4; R3.2, docs/references.md): the basis and its
// evaluation, shared by the fit (rfa) and the model table.
#pragma once
#include "aerorom/api.h"
#include <span>
#include <vector>

#include "aerorom/types.hpp"

namespace aerorom {

/// Roger basis at sbar = ik: b[0] = 1 (C0), b[1] = ik (C1), b[2+n] = ik / (ik + gamma_n).
AEROROM_API std::vector<cplx> roger_basis(double k, std::span<const double> poles);
/// Q~(ik) = sum_t coeffs[t] b[t]; coeffs has poles.size() + 2 terms (C0, C1, C2, ...).
AEROROM_API cplx roger_eval(double k, std::span<const double> poles, std::span<const double> coeffs);

}  // namespace aerorom
