// Scheduled frequency response Q~(ik) of a model table at any (M, alpha), for many k at once.
// One implementation: ModelTable::frequency_response (the runtime query, used by validate);
// these functions only collect its answers.
#include <cmath>

#include "aerorom/error.hpp"
#include "aerorom/model_table.hpp"

namespace aerorom {

FrequencyResponse frequency_response(const ModelTable& t, double mach, double alpha_deg, std::span<const double> k) {
  const ModelData& m = t.data();
  FrequencyResponse r;
  r.k.assign(k.begin(), k.end());
  r.loads = m.loads;
  r.motions = m.motions;
  r.poles.resize(t.n_poles());
  r.grid = t.poles(mach, alpha_deg, r.poles);
  r.clamped = r.grid.any();
  const std::size_t nl = t.n_loads(), nh = t.n_motions();
  r.Q = NdArray<cplx>({k.size(), nl, nh});
  for (std::size_t q = 0; q < k.size(); ++q) t.frequency_response(mach, alpha_deg, k[q], r.Q.data.data() + q * nl * nh);
  return r;
}

FrequencyResponse frequency_response(const ModelData& m, double mach, double alpha_deg, std::span<const double> k) {
  return frequency_response(ModelTable(m, OutOfGrid::clamp), mach, alpha_deg, k);
}

}  // namespace aerorom
