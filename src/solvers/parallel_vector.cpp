#include "parallel_vector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "../system/parallel.hpp"

namespace flexdyn::solvers::detail {

namespace {

/// Vectors of a combination handled entry by entry (ARKStep's: up to the 10 of Verner's
/// extended stages and the dense output's few); more go to the serial operation.
constexpr int kMaxVectors = 16;
/// Entries below which the serial operation is used (tens of microseconds of work), and the
/// entries of a chunk (about 680 nodes' blocks of 12).
constexpr system::parallel::Grain kEntries{40000, 8192};
/// Loops over chunks of kEntries.chunk entries: every chunk a task.
constexpr system::parallel::Grain kChunks{2, 1};
/// Chunks of a reduction's partial sums on the stack (33.5 M entries; the serial norm beyond).
constexpr int kMaxChunks = 4096;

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

/// A serial N_Vector over entries [begin, begin + length) of another one's data, on the stack:
/// the serial operations on such views compute each entry as on the whole vector.
struct View {
  _generic_N_Vector vector;
  _N_VectorContent_Serial content;
  View(N_Vector whole, sunindextype begin, sunindextype length) {
    content.length = length;
    content.own_data = SUNFALSE;
    content.data = NV_DATA_S(whole) + begin;
    vector.content = &content;
    vector.ops = whole->ops;
    vector.sunctx = whole->sunctx;
  }
  N_Vector get() { return &vector; }
};

/// Chunks of entries fixed by the vector's length alone (not by the threads), so that the
/// per-chunk partial sums of a reduction are the same on any thread count.
int chunk_count(sunindextype n) {
  return static_cast<int>((n + kEntries.chunk - 1) / kEntries.chunk);
}
sunindextype chunk_begin(int c) {
  return static_cast<sunindextype>(c) * kEntries.chunk;
}
sunindextype chunk_length(sunindextype n, int c) {
  return std::min<sunindextype>(kEntries.chunk, n - chunk_begin(c));
}
bool serial_length(N_Vector v) {
  const sunindextype n = NV_LENGTH_S(v);
  return n < kEntries.min_count || n > 0x7fffffff;
}

/// op(x, y, z) on the whole vectors when they are short, else on every chunk over the threads:
/// each vector's chunk a view, the same view for the same vector (the serial operations test
/// aliasing, z == x, by pointer). x and y may be null (not an operand).
template <class Op>
void on_chunks(N_Vector x, N_Vector y, N_Vector z, const Op& op) {
  if (serial_length(z)) return op(x, y, z);
  const sunindextype n = NV_LENGTH_S(z);
  system::parallel::for_each(chunk_count(n), kChunks, [&](int c) {
    const sunindextype b = chunk_begin(c), l = chunk_length(n, c);
    View zv(z, b, l);
    std::optional<View> xv, yv;
    N_Vector xc = nullptr, yc = nullptr;
    if (x) xc = x == z ? zv.get() : xv.emplace(x, b, l).get();
    if (y) yc = y == z ? zv.get() : y == x ? xc : yv.emplace(y, b, l).get();
    op(xc, yc, zv.get());
  });
}

// the serial element-wise operations of N_Vector_Serial, on chunks
void shared_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  on_chunks(x, y, z, [a, b](N_Vector xc, N_Vector yc, N_Vector zc) {
    N_VLinearSum_Serial(a, xc, b, yc, zc);
  });
}
void shared_scale(sunrealtype c, N_Vector x, N_Vector z) {
  on_chunks(x, nullptr, z, [c](N_Vector xc, N_Vector, N_Vector zc) { N_VScale_Serial(c, xc, zc); });
}
void shared_abs(N_Vector x, N_Vector z) {
  on_chunks(x, nullptr, z, [](N_Vector xc, N_Vector, N_Vector zc) { N_VAbs_Serial(xc, zc); });
}
void shared_inv(N_Vector x, N_Vector z) {
  on_chunks(x, nullptr, z, [](N_Vector xc, N_Vector, N_Vector zc) { N_VInv_Serial(xc, zc); });
}
void shared_add_const(N_Vector x, sunrealtype b, N_Vector z) {
  on_chunks(x, nullptr, z,
            [b](N_Vector xc, N_Vector, N_Vector zc) { N_VAddConst_Serial(xc, b, zc); });
}
void shared_prod(N_Vector x, N_Vector y, N_Vector z) {
  on_chunks(x, y, z, [](N_Vector xc, N_Vector yc, N_Vector zc) { N_VProd_Serial(xc, yc, zc); });
}
void shared_const(sunrealtype c, N_Vector z) {
  on_chunks(nullptr, nullptr, z, [c](N_Vector, N_Vector, N_Vector zc) { N_VConst_Serial(c, zc); });
}

/// The weighted root-mean-square norm sqrt(sum (x_i w_i)^2 / n): each chunk's sum by the serial
/// loop, the chunks' sums added in their order. The bits differ from N_VWrmsNorm_Serial's single
/// sum by round-off, and are the same on any thread count.
sunrealtype shared_wrms_norm(N_Vector x, N_Vector w) {
  if (serial_length(x)) return N_VWrmsNorm_Serial(x, w);
  const sunindextype n = NV_LENGTH_S(x);
  const int chunks = chunk_count(n);
  if (chunks > kMaxChunks) return N_VWrmsNorm_Serial(x, w);
  std::array<double, kMaxChunks> partial;  // the first `chunks` written below
  system::parallel::for_each(chunks, kChunks, [&](int c) {
    View xv(x, chunk_begin(c), chunk_length(n, c)), wv(w, chunk_begin(c), chunk_length(n, c));
    partial[c] = N_VWSqrSumLocal_Serial(xv.get(), wv.get());
  });
  double sum = 0.0;
  for (int c = 0; c < chunks; ++c) sum += partial[c];
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace

void share_linear_combinations(N_Vector v) {
  v->ops->nvlinearcombination = shared_linear_combination;
}

void share_vector_operations(N_Vector v) {
  share_linear_combinations(v);
  v->ops->nvlinearsum = shared_linear_sum;
  v->ops->nvscale = shared_scale;
  v->ops->nvabs = shared_abs;
  v->ops->nvinv = shared_inv;
  v->ops->nvaddconst = shared_add_const;
  v->ops->nvprod = shared_prod;
  v->ops->nvconst = shared_const;
  v->ops->nvwrmsnorm = shared_wrms_norm;
}

}  // namespace flexdyn::solvers::detail
