// The fixed-length N_Vector operations (plant_model/src/fixed_nvector.hpp)
// against SUNDIALS' serial ones: every operation CVODE uses, on the special
// coefficients each has a case for (1, -1, a == b, a == -b, 0) and on
// general ones, in place and out of place. Equality is bitwise: the fixed
// versions must not change a single rounding, or the bench's outputs would
// depend on which table is installed.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "../../plant_model/src/fixed_nvector.hpp"

namespace {

using hilbench::plant::detail::kFixedNVectorLength;
using hilbench::plant::detail::use_fixed_length_ops;
constexpr int kN = static_cast<int>(kFixedNVectorLength);

struct Ctx {
    Ctx() { EXPECT_EQ(SUNContext_Create(nullptr, &ctx), 0); }
    ~Ctx() { SUNContext_Free(&ctx); }
    SUNContext ctx = nullptr;
};

struct VecDeleter {
    void operator()(N_Vector v) const { N_VDestroy(v); }
};
using Vec = std::unique_ptr<std::remove_pointer_t<N_Vector>, VecDeleter>;

// Two families of vectors with the same contents: serial ops and fixed ops.
struct Pair {
    Pair(SUNContext ctx, bool fused, std::mt19937_64& rng) {
        for (std::size_t k = 0; k < kVecs; ++k) {
            s[k].reset(N_VNew_Serial(kN, ctx));
            f[k].reset(N_VNew_Serial(kN, ctx));
            if (fused) {
                N_VEnableFusedOps_Serial(s[k].get(), SUNTRUE);
                N_VEnableFusedOps_Serial(f[k].get(), SUNTRUE);
            }
            EXPECT_TRUE(use_fixed_length_ops(f[k].get()));
            std::uniform_real_distribution<double> u(-3.0, 3.0);
            for (int i = 0; i < kN; ++i) {
                const double v = u(rng) * std::pow(10.0, static_cast<int>(u(rng) * 2));
                NV_Ith_S(s[k].get(), i) = v;
                NV_Ith_S(f[k].get(), i) = v;
            }
        }
    }
    static constexpr std::size_t kVecs = 5;
    std::array<Vec, kVecs> s, f;
    N_Vector S(int k) { return s[static_cast<std::size_t>(k)].get(); }
    N_Vector F(int k) { return f[static_cast<std::size_t>(k)].get(); }
    // Bitwise equal, every vector.
    void expect_same(const char* what) {
        for (int k = 0; k < static_cast<int>(kVecs); ++k) {
            EXPECT_EQ(std::memcmp(N_VGetArrayPointer(S(k)), N_VGetArrayPointer(F(k)), sizeof(double) * kN), 0)
                << what << ": vector " << k;
        }
    }
};

const double kCoefficients[] = {1.0, -1.0, 0.0, 0.37, -2.5, 1e-7};

bool bits_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(FixedNVector, IsInstalledOnlyOnASerialVectorOfItsLength) {
    Ctx c;
    Vec six(N_VNew_Serial(kN, c.ctx)), seven(N_VNew_Serial(kN + 1, c.ctx));
    EXPECT_TRUE(use_fixed_length_ops(six.get()));
    EXPECT_FALSE(use_fixed_length_ops(seven.get()));
    EXPECT_FALSE(use_fixed_length_ops(nullptr));
    // A clone (how CVODE makes its own vectors) inherits the table.
    Vec clone(N_VClone(six.get()));
    EXPECT_EQ(clone->ops->nvlinearsum, six->ops->nvlinearsum);
    EXPECT_NE(seven->ops->nvlinearsum, six->ops->nvlinearsum);
}

TEST(FixedNVector, LinearSumMatchesSerialInEveryCaseAndAliasing) {
    Ctx c;
    std::mt19937_64 rng(7);
    for (double a : kCoefficients) {
        for (double b : kCoefficients) {
            // z distinct, z == x, z == y (both BLAS-style in-place cases).
            for (int alias = 0; alias < 3; ++alias) {
                Pair p(c.ctx, false, rng);
                const int z = alias == 0 ? 2 : alias == 1 ? 0 : 1;
                N_VLinearSum(a, p.S(0), b, p.S(1), p.S(z));
                N_VLinearSum(a, p.F(0), b, p.F(1), p.F(z));
                p.expect_same("linear sum");
            }
            Pair p(c.ctx, false, rng);  // a == b exactly, and a == -b
            N_VLinearSum(a, p.S(0), a, p.S(1), p.S(2));
            N_VLinearSum(a, p.F(0), a, p.F(1), p.F(2));
            N_VLinearSum(a, p.S(0), -a, p.S(1), p.S(3));
            N_VLinearSum(a, p.F(0), -a, p.F(1), p.F(3));
            p.expect_same("linear sum, a = +-b");
        }
    }
}

TEST(FixedNVector, ElementwiseOperationsAndNormsMatchSerial) {
    Ctx c;
    std::mt19937_64 rng(11);
    for (double k : kCoefficients) {
        Pair p(c.ctx, false, rng);
        N_VScale(k, p.S(0), p.S(1));
        N_VScale(k, p.F(0), p.F(1));
        N_VScale(k, p.S(2), p.S(2));
        N_VScale(k, p.F(2), p.F(2));
        N_VAddConst(p.S(3), k, p.S(4));
        N_VAddConst(p.F(3), k, p.F(4));
        p.expect_same("scale, add const");
        N_VCompare(std::abs(k), p.S(0), p.S(3));
        N_VCompare(std::abs(k), p.F(0), p.F(3));
        p.expect_same("compare");
    }
    Pair p(c.ctx, false, rng);
    EXPECT_TRUE(bits_equal(N_VWrmsNorm(p.S(0), p.S(1)), N_VWrmsNorm(p.F(0), p.F(1))));
    EXPECT_TRUE(bits_equal(N_VWSqrSumLocal(p.S(0), p.S(1)), N_VWSqrSumLocal(p.F(0), p.F(1))));
    EXPECT_TRUE(bits_equal(N_VDotProd(p.S(0), p.S(1)), N_VDotProd(p.F(0), p.F(1))));
    EXPECT_TRUE(bits_equal(N_VMaxNorm(p.S(2)), N_VMaxNorm(p.F(2))));
    EXPECT_TRUE(bits_equal(N_VMin(p.S(2)), N_VMin(p.F(2))));
    N_VProd(p.S(0), p.S(1), p.S(2));
    N_VProd(p.F(0), p.F(1), p.F(2));
    N_VDiv(p.S(0), p.S(1), p.S(3));
    N_VDiv(p.F(0), p.F(1), p.F(3));
    N_VAbs(p.S(3), p.S(4));
    N_VAbs(p.F(3), p.F(4));
    N_VInv(p.S(4), p.S(4));
    N_VInv(p.F(4), p.F(4));
    p.expect_same("prod, div, abs, inv");
    N_VConst(0.25, p.S(0));
    N_VConst(0.25, p.F(0));
    p.expect_same("const");
    // The norm of a zero vector is zero (SUNRsqrt's guard).
    N_VConst(0.0, p.F(1));
    EXPECT_EQ(N_VWrmsNorm(p.F(1), p.F(2)), 0.0);
}

TEST(FixedNVector, FusedOperationsMatchSerial) {
    Ctx c;
    std::mt19937_64 rng(13);
    for (int nvec = 1; nvec <= 4; ++nvec) {
        for (double c0 : {1.0, 0.5}) {
            for (int alias = 0; alias < 2; ++alias) {
                Pair p(c.ctx, true, rng);
                double coef[4] = {c0, -1.25, 0.75, 3.0};
                N_Vector xs[4], xf[4];
                for (int i = 0; i < 4; ++i) {
                    xs[i] = p.S(i);
                    xf[i] = p.F(i);
                }
                // z == X[0] (CVODE's in-place form) or a separate z.
                N_Vector zs = alias == 0 ? p.S(4) : p.S(0);
                N_Vector zf = alias == 0 ? p.F(4) : p.F(0);
                ASSERT_EQ(N_VLinearCombination(nvec, coef, xs, zs), N_VLinearCombination(nvec, coef, xf, zf));
                p.expect_same("linear combination");
            }
        }
        for (int alias = 0; alias < 2; ++alias) {
            Pair p(c.ctx, true, rng);
            double a[3] = {0.5, -2.0, 1.0};
            N_Vector ys[3] = {p.S(1), p.S(2), p.S(3)}, yf[3] = {p.F(1), p.F(2), p.F(3)};
            N_Vector zs[3] = {p.S(4), p.S(2), p.S(3)}, zf[3] = {p.F(4), p.F(2), p.F(3)};
            const int n = std::min(nvec, 3);
            if (alias == 0) {
                N_VScaleAddMulti(n, a, p.S(0), ys, ys);  // Y == Z: in place
                N_VScaleAddMulti(n, a, p.F(0), yf, yf);
            } else {
                N_VScaleAddMulti(n, a, p.S(0), ys, zs);
                N_VScaleAddMulti(n, a, p.F(0), yf, zf);
            }
            p.expect_same("scale add multi");
            N_VScaleVectorArray(n, a, ys, alias == 0 ? ys : zs);
            N_VScaleVectorArray(n, a, yf, alias == 0 ? yf : zf);
            p.expect_same("scale vector array");
        }
    }
}
