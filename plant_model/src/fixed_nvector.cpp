#include "fixed_nvector.hpp"

#include <cmath>

namespace hilbench::plant::detail {
namespace {

// Every operation below follows the serial N_Vector's definition: the same
// special cases, tested in the same order, and the same expression per
// element (so that, e.g., a*(x + y) stays a*(x + y) and is not turned into
// a*x + a*y, which rounds differently).
// The loops over the vector's N entries are unrolled: at N = 6 a loop's
// counter and branch were half of each operation's instructions (CVODE calls
// N_VLinearSum about 180 times per control period). Unrolling keeps every
// element's expression and the order of the reductions, so the results
// stay bit-identical (FixedNVector.* checks).
#define HILBENCH_UNROLL_N _Pragma("GCC unroll 8")

template <int N>
struct Ops {
    static double* d(N_Vector v) { return NV_DATA_S(v); }

    // y <- a x + y
    static void axpy(double a, const double* x, double* y) {
        if (a == 1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) y[i] += x[i];
        } else if (a == -1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) y[i] -= x[i];
        } else {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) y[i] += a * x[i];
        }
    }

    static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
        const double* xd = d(x);
        const double* yd = d(y);
        double* zd = d(z);
        if (b == 1.0 && z == y) return axpy(a, xd, zd);
        if (a == 1.0 && z == x) return axpy(b, yd, zd);
        if (a == 1.0 && b == 1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = xd[i] + yd[i];
        } else if (a == 1.0 && b == -1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = xd[i] - yd[i];
        } else if (a == -1.0 && b == 1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = yd[i] - xd[i];
        } else if (a == 1.0) {  // b y + x
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = (b * yd[i]) + xd[i];
        } else if (b == 1.0) {  // a x + y
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + yd[i];
        } else if (a == -1.0) {  // b y - x
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = (b * yd[i]) - xd[i];
        } else if (b == -1.0) {  // a x - y
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) - yd[i];
        } else if (a == b) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] + yd[i]);
        } else if (a == -b) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = a * (xd[i] - yd[i]);
        } else {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
        }
    }

    static void scale(double c, N_Vector x, N_Vector z) {
        const double* xd = d(x);
        double* zd = d(z);
        if (z == x) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] *= c;
        } else if (c == 1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = xd[i];
        } else if (c == -1.0) {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = -xd[i];
        } else {
            HILBENCH_UNROLL_N
            for (int i = 0; i < N; ++i) zd[i] = c * xd[i];
        }
    }

    static void constant(double c, N_Vector z) {
        double* zd = d(z);
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) zd[i] = c;
    }
    static void prod(N_Vector x, N_Vector y, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = d(x)[i] * d(y)[i];
    }
    static void div(N_Vector x, N_Vector y, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = d(x)[i] / d(y)[i];
    }
    static void abs(N_Vector x, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = std::fabs(d(x)[i]);
    }
    static void inv(N_Vector x, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = 1.0 / d(x)[i];
    }
    static void add_const(N_Vector x, double b, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = d(x)[i] + b;
    }
    static void compare(double c, N_Vector x, N_Vector z) {
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) d(z)[i] = std::fabs(d(x)[i]) >= c ? 1.0 : 0.0;
    }
    static double dot(N_Vector x, N_Vector y) {
        double sum = 0.0;
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) sum += d(x)[i] * d(y)[i];
        return sum;
    }
    static double max_norm(N_Vector x) {
        double m = 0.0;
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) {
            if (std::fabs(d(x)[i]) > m) m = std::fabs(d(x)[i]);
        }
        return m;
    }
    static double min(N_Vector x) {
        double m = d(x)[0];
        HILBENCH_UNROLL_N
        for (int i = 1; i < N; ++i) {
            if (d(x)[i] < m) m = d(x)[i];
        }
        return m;
    }
    static double wsqrsum(N_Vector x, N_Vector w) {
        double sum = 0.0;
        HILBENCH_UNROLL_N
        for (int i = 0; i < N; ++i) {
            const double p = d(x)[i] * d(w)[i];
            sum += p * p;
        }
        return sum;
    }
    static double wrms_norm(N_Vector x, N_Vector w) {
        const double s = wsqrsum(x, w) / static_cast<double>(N);
        return s <= 0.0 ? 0.0 : std::sqrt(s);
    }

    static int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
        if (nvec < 1) return -1;
        if (nvec == 1) {
            scale(c[0], X[0], z);
            return 0;
        }
        if (nvec == 2) {
            linear_sum(c[0], X[0], c[1], X[1], z);
            return 0;
        }
        double* zd = d(z);
        if (X[0] == z) {
            if (c[0] != 1.0) {
                HILBENCH_UNROLL_N
                for (int j = 0; j < N; ++j) zd[j] *= c[0];
            }
        } else {
            const double* xd = d(X[0]);
            HILBENCH_UNROLL_N
            for (int j = 0; j < N; ++j) zd[j] = c[0] * xd[j];
        }
        for (int i = 1; i < nvec; ++i) {
            const double* xd = d(X[i]);
            HILBENCH_UNROLL_N
            for (int j = 0; j < N; ++j) zd[j] += c[i] * xd[j];
        }
        return 0;
    }

    static int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
        if (nvec < 1) return -1;
        if (nvec == 1) {
            linear_sum(a[0], x, 1.0, Y[0], Z[0]);
            return 0;
        }
        const double* xd = d(x);
        if (Y == Z) {
            for (int i = 0; i < nvec; ++i) {
                double* yd = d(Y[i]);
                HILBENCH_UNROLL_N
                for (int j = 0; j < N; ++j) yd[j] += a[i] * xd[j];
            }
            return 0;
        }
        for (int i = 0; i < nvec; ++i) {
            const double* yd = d(Y[i]);
            double* zd = d(Z[i]);
            HILBENCH_UNROLL_N
            for (int j = 0; j < N; ++j) zd[j] = a[i] * xd[j] + yd[j];
        }
        return 0;
    }

    static int scale_vector_array(int nvec, double* c, N_Vector* X, N_Vector* Z) {
        if (nvec < 1) return -1;
        if (nvec == 1) {
            scale(c[0], X[0], Z[0]);
            return 0;
        }
        if (X == Z) {
            for (int i = 0; i < nvec; ++i) {
                double* xd = d(X[i]);
                HILBENCH_UNROLL_N
                for (int j = 0; j < N; ++j) xd[j] *= c[i];
            }
            return 0;
        }
        for (int i = 0; i < nvec; ++i) {
            const double* xd = d(X[i]);
            double* zd = d(Z[i]);
            HILBENCH_UNROLL_N
            for (int j = 0; j < N; ++j) zd[j] = c[i] * xd[j];
        }
        return 0;
    }

    static void install(N_Vector v) {
        N_Vector_Ops o = v->ops;
        o->nvlinearsum = &linear_sum;
        o->nvconst = &constant;
        o->nvprod = &prod;
        o->nvdiv = &div;
        o->nvscale = &scale;
        o->nvabs = &abs;
        o->nvinv = &inv;
        o->nvaddconst = &add_const;
        o->nvdotprod = &dot;
        o->nvmaxnorm = &max_norm;
        o->nvwrmsnorm = &wrms_norm;
        o->nvmin = &min;
        o->nvcompare = &compare;
        o->nvdotprodlocal = &dot;
        o->nvmaxnormlocal = &max_norm;
        o->nvminlocal = &min;
        o->nvwsqrsumlocal = &wsqrsum;
        // The fused operations only where they are enabled: CVODE chooses
        // its code path by whether the pointer is set.
        if (o->nvlinearcombination != nullptr) o->nvlinearcombination = &linear_combination;
        if (o->nvscaleaddmulti != nullptr) o->nvscaleaddmulti = &scale_add_multi;
        if (o->nvscalevectorarray != nullptr) o->nvscalevectorarray = &scale_vector_array;
    }
};

}  // namespace

bool use_fixed_length_ops(N_Vector v) {
    if (v == nullptr || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return false;
    if (N_VGetLength(v) != kFixedNVectorLength) return false;
    Ops<kFixedNVectorLength>::install(v);
    return true;
}

}  // namespace hilbench::plant::detail
