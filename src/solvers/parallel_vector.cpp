#include "parallel_vector.hpp"

#include <array>

#include "../system/parallel.hpp"

namespace flexdyn::solvers::detail {

namespace {

/// Vectors of a combination handled entry by entry (ARKStep's: up to the 10 of Verner's
/// extended stages and the dense output's few); more go to the serial operation.
constexpr int kMaxVectors = 16;
/// Entries below which the serial operation is used (tens of microseconds of work), and the
/// entries of a chunk (about 680 nodes' blocks of 12).
constexpr system::parallel::Grain kEntries{40000, 8192};

struct Combination {
  int count;
  std::array<double, kMaxVectors> c;
  std::array<const double*, kMaxVectors> x;
  double* z;
  bool in_place;  // X[0] == z
};

/// z_j = sum_i c_i X_i,j in N_VLinearCombination_Serial's order for its three cases of three or
/// more vectors: the first term c_0 X_0,j (z_j itself when X_0 is z and c_0 = 1, z_j c_0 when X_0
/// is z), then + c_i X_i,j for i = 1, 2, ... (each entry's sequence of roundings is the serial
/// loop's, whose vector-by-vector order differs only in which entry comes first).
inline void combine_entry(const Combination& k, sunindextype j) {
  double s;
  if (k.in_place)
    s = k.c[0] == 1.0 ? k.z[j] : k.z[j] * k.c[0];
  else
    s = k.c[0] * k.x[0][j];
  for (int i = 1; i < k.count; ++i) s += k.c[i] * k.x[i][j];
  k.z[j] = s;
}

int shared_linear_combination(int nvec, sunrealtype* c, N_Vector* X, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(z);
  if (nvec < 3 || nvec > kMaxVectors || n < kEntries.min_count || n > 0x7fffffff)
    return N_VLinearCombination_Serial(nvec, c, X, z);
  Combination k;
  k.count = nvec;
  k.z = NV_DATA_S(z);
  k.in_place = X[0] == z;
  for (int i = 0; i < nvec; ++i) {
    k.c[i] = c[i];
    k.x[i] = NV_DATA_S(X[i]);
    // z among the later terms: the serial loop reads its partial sums there; left to it
    if (i > 0 && X[i] == z) return N_VLinearCombination_Serial(nvec, c, X, z);
  }
  system::parallel::for_each(static_cast<int>(n), kEntries,
                             [&k](int j) { combine_entry(k, static_cast<sunindextype>(j)); });
  return 0;
}

}  // namespace

void share_linear_combinations(N_Vector v) {
  v->ops->nvlinearcombination = shared_linear_combination;
}

}  // namespace flexdyn::solvers::detail
