// The linear combination of SUNDIALS' serial vector shared out over threads
// (src/solvers/parallel_vector.hpp) must give the bits of N_VLinearCombination_Serial, for each
// of its cases of three or more vectors, on 1, 2 and 3 threads, and leave to the serial
// operation the cases it does not take (two vectors, z among the later terms, small vectors).

#include "../../src/solvers/parallel_vector.hpp"

#include <gtest/gtest.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "flexdyn/system/threads.hpp"

namespace flexdyn::solvers::detail {
namespace {

constexpr sunindextype kLarge = 100003;  // above the shared operation's 40 000 entries, odd

class SharedCombination : public ::testing::Test {
 protected:
  void SetUp() override { SUNContext_Create(nullptr, &ctx_); }
  void TearDown() override {
    for (N_Vector v : vectors_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
    system::set_thread_count(system::available_cores());
  }
  /// A serial vector of n entries spread over many binades (signs mixed), the shared operation
  /// installed when `shared`.
  N_Vector random_vector(sunindextype n, bool shared, unsigned seed) {
    N_Vector v = N_VNew_Serial(n, ctx_);
    N_VEnableFusedOps_Serial(v, SUNTRUE);
    if (shared) share_linear_combinations(v);
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-30, 30);
    double* d = N_VGetArrayPointer(v);
    for (sunindextype i = 0; i < n; ++i) d[i] = std::ldexp(mantissa(gen), exponent(gen));
    vectors_.push_back(v);
    return v;
  }
  static bool same_bits(N_Vector a, N_Vector b) {
    return N_VGetLength(a) == N_VGetLength(b) &&
           std::memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b),
                       sizeof(double) * static_cast<std::size_t>(N_VGetLength(a))) == 0;
  }
  /// The combination of `count` vectors by the shared operation on `threads` threads and by
  /// the serial one, z = X[0] when in_place; true when the results are the same bits.
  bool combination_matches(sunindextype n, int count, bool in_place, double c0, int threads,
                           bool z_later = false) {
    std::vector<double> c(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) c[static_cast<std::size_t>(i)] = 0.1 * (i + 1) - 0.35;
    c[0] = c0;
    std::vector<N_Vector> xs, xp;  // serial and shared copies of the same values
    for (int i = 0; i < count; ++i) {
      xs.push_back(random_vector(n, false, 11u + static_cast<unsigned>(i)));
      xp.push_back(random_vector(n, true, 11u + static_cast<unsigned>(i)));
    }
    N_Vector zs = in_place ? xs[0] : random_vector(n, false, 99u);
    N_Vector zp = in_place ? xp[0] : random_vector(n, true, 99u);
    if (z_later) {
      zs = xs[1];
      zp = xp[1];
    }
    system::set_thread_count(threads);
    EXPECT_EQ(N_VLinearCombination_Serial(count, c.data(), xs.data(), zs), 0);
    EXPECT_EQ(N_VLinearCombination(count, c.data(), xp.data(), zp), 0);
    return same_bits(zs, zp);
  }

  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> vectors_;
};

TEST_F(SharedCombination, InstalledOnTheVectorAndItsClones) {
  N_Vector v = random_vector(10, true, 1u);
  N_Vector w = N_VClone(v);
  vectors_.push_back(w);
  EXPECT_NE(v->ops->nvlinearcombination, N_VLinearCombination_Serial);
  EXPECT_EQ(w->ops->nvlinearcombination, v->ops->nvlinearcombination);
}

TEST_F(SharedCombination, NewVectorIsTheSerialBitsOnAnyThreadCount) {
  for (const int threads : {1, 2, 3})
    for (const int count : {3, 6, 10})
      EXPECT_TRUE(combination_matches(kLarge, count, false, 0.7, threads))
          << count << " vectors, " << threads << " threads";
}

TEST_F(SharedCombination, InPlaceSumsAreTheSerialBits) {
  for (const int threads : {1, 2, 3}) {
    EXPECT_TRUE(combination_matches(kLarge, 9, true, 1.0, threads)) << threads;   // z += ...
    EXPECT_TRUE(combination_matches(kLarge, 9, true, -0.3, threads)) << threads;  // z = c z + ...
  }
}

TEST_F(SharedCombination, CasesLeftToTheSerialOperationAreItsBits) {
  EXPECT_TRUE(combination_matches(kLarge, 2, false, 0.7, 2));                    // a linear sum
  EXPECT_TRUE(combination_matches(kLarge, 5, false, 0.7, 2, /*z_later=*/true));  // z = X[1]
  EXPECT_TRUE(combination_matches(1000, 6, false, 0.7, 2));                      // small
  EXPECT_TRUE(combination_matches(kLarge, 20, false, 0.7, 2));                   // many vectors
}

}  // namespace
}  // namespace flexdyn::solvers::detail
