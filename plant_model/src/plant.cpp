#include "hilbench/plant_model/plant.hpp"

#include "fixed_nvector.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hilbench::plant {

namespace {
constexpr int kBodyStates = 6;  // (phi, theta, psi, p, q, r): CVODE's vector in kContinuous
static_assert(kBodyStates == detail::kFixedNVectorLength);
}  // namespace

RotorVec Plant::MotorSegment::speed_at(double t_s) const {
    const double dt = std::max(t_s - t0_s, 0.0);
    RotorVec w = RotorVec::Zero();
    for (int i = 0; i < rotor_count; ++i) {
        w(i) = target_radps(i) + (w0_radps(i) - target_radps(i)) * std::exp(-rate_per_s(i) * dt);
    }
    return w;
}

Vec3 Plant::MotorSegment::omega_held_at(double t_s) const {
    const double s = std::max(t_s - t0_s, 0.0);
    Vec3 om = omega_held0_B_radps + disturbance_accel_B_radps2 * s;
    // The rotors share one or two lag rates (spin-up, spin-down), so the
    // exponential is computed once per distinct rate: this runs at every
    // right-hand-side evaluation.
    double last_rate = -1.0;
    double m1 = 0.0;  // expm1(-r s)
    for (int i = 0; i < rotor_count; ++i) {
        // w = T + D e^{-r s}: w^2 = T^2 + 2 T D e^{-r s} + D^2 e^{-2 r s}, so
        // int_0^s w^2 = T^2 s + 2 T D (1 - e^{-r s})/r + D^2 (1 - e^{-2 r s})/(2 r),
        // with 1 - e^{-x} as -expm1(-x) to keep its digits for small s, and
        // expm1(-2x) = expm1(-x) (expm1(-x) + 2).
        const double T = target_radps(i);
        const double D = w0_radps(i) - T;
        const double r = rate_per_s(i);
        if (r != last_rate) {
            m1 = std::expm1(-r * s);
            last_rate = r;
        }
        const double i1 = -m1 / r;
        const double i2 = -(m1 * (m1 + 2.0)) / (2.0 * r);
        om += accel_per_w2[static_cast<std::size_t>(i)] * (T * T * s + 2.0 * T * D * i1 + D * D * i2);
    }
    return om;
}

void Plant::MotorSegment::fold() {
    // w_i^2 = T^2 + 2 T D e^{-r s} + D^2 e^{-2 r s} (omega_held_at): the
    // constant parts of all rotors add to G, the exponential parts of the
    // rotors that share a rate to u_r and v_r.
    held_accel_B_radps2 = disturbance_accel_B_radps2;
    group_count = 0;
    for (int i = 0; i < rotor_count; ++i) {
        const double T = target_radps(i);
        const double D = w0_radps(i) - T;
        const double r = rate_per_s(i);
        const Vec3& a = accel_per_w2[static_cast<std::size_t>(i)];
        held_accel_B_radps2 += a * (T * T);
        int g = 0;
        while (g < group_count && groups[static_cast<std::size_t>(g)].rate_per_s != r) ++g;
        auto& grp = groups[static_cast<std::size_t>(g)];
        if (g == group_count) {
            grp = RateGroup{r, Vec3::Zero(), Vec3::Zero()};
            ++group_count;
        }
        grp.u_radps += a * (2.0 * T * D / r);
        grp.v_radps += a * (D * D / (2.0 * r));
    }
    cached_t_s_ = std::numeric_limits<double>::quiet_NaN();
}

void Plant::MotorSegment::held_at(double t_s, Vec3& om, Vec3& th) const {
    if (t_s == cached_t_s_) {
        om = cached_omega_held_;
        th = cached_theta_held_;
        return;
    }
    const double s = std::max(t_s - t0_s, 0.0);
    om = omega_held0_B_radps + held_accel_B_radps2 * s;
    th = theta_held0_B_rad + (omega_held0_B_radps + held_accel_B_radps2 * (0.5 * s)) * s;
    for (int g = 0; g < group_count; ++g) {
        const RateGroup& grp = groups[static_cast<std::size_t>(g)];
        const double r = grp.rate_per_s;
        // 1 - e^{-x} as -expm1(-x) keeps its digits for small s, and
        // 1 - e^{-2x} = -expm1(-x) (expm1(-x) + 2). s - e1/r is the integral
        // of e1 (it cancels for small r s, but its absolute error stays
        // at the rounding of s).
        const double m1 = std::expm1(-r * s);
        const double e1 = -m1;
        const double e2 = -(m1 * (m1 + 2.0));
        om += grp.u_radps * e1 + grp.v_radps * e2;
        th += grp.u_radps * (s - e1 / r) + grp.v_radps * (s - e2 / (2.0 * r));
    }
    cached_t_s_ = t_s;
    cached_omega_held_ = om;
    cached_theta_held_ = th;
}

SundialsError::SundialsError(const std::string& call, int code, const std::string& detail)
    : std::runtime_error(call + " failed with code " + std::to_string(code) + (detail.empty() ? "" : ": " + detail)),
      code_(code) {}

// RAII for every SUNDIALS object. Members are declared in creation order, so
// destruction runs in reverse: CVODE memory, solvers, matrix, vector, then
// the context that all of them were created in.
struct Plant::Cvode {
    struct ContextDeleter {
        void operator()(SUNContext c) const { SUNContext_Free(&c); }
    };
    struct VectorDeleter {
        void operator()(N_Vector v) const { N_VDestroy(v); }
    };
    struct MatrixDeleter {
        void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
    };
    struct LinSolDeleter {
        void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
    };
    struct NonlinSolDeleter {
        void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
    };
    struct MemDeleter {
        void operator()(void* m) const { CVodeFree(&m); }
    };
    std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx;
    std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y;
    std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> A;
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinSolDeleter> ls;
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinSolDeleter> nls;
    std::unique_ptr<void, MemDeleter> mem;
    std::string last_message;  // filled by the error handler
};

struct Plant::Callbacks {
    static bool all_finite(const double* x, int n) {
        for (int i = 0; i < n; ++i) {
            if (!std::isfinite(x[i])) return false;
        }
        return true;
    }
    static int rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
        auto* self = static_cast<Plant*>(user);
        const double* x = N_VGetArrayPointer(y);
        double* xd = N_VGetArrayPointer(ydot);
        if (!all_finite(x, 6 + self->model_.rotor_count())) return 1;  // recoverable: CVODE retries with a smaller step
        self->model_.derivative(x, self->target_speed_, self->disturbance_, xd);
        return 0;
    }
    // kContinuous: the six rigid-body states, with the rotor speeds of the
    // segment's closed-form lag at t.
    static int rhs_body(realtype t, N_Vector y, N_Vector ydot, void* user) {
        auto* self = static_cast<Plant*>(user);
        const double* x = N_VGetArrayPointer(y);
        if (!all_finite(x, kBodyStates)) return 1;
        self->model_.body_derivative_split(x, self->motors_.omega_held_at(t), N_VGetArrayPointer(ydot));
        return 0;
    }
    // split_angles: the six states are (xi, z), euler = xi + theta_held.
    static int rhs_body_angle(realtype t, N_Vector y, N_Vector ydot, void* user) {
        auto* self = static_cast<Plant*>(user);
        const double* x = N_VGetArrayPointer(y);
        if (!all_finite(x, kBodyStates)) return 1;
        Vec3 omega_held;
        Vec3 theta_held;
        self->motors_.held_at(t, omega_held, theta_held);
        self->model_.body_derivative_split_angle(x, omega_held, theta_held, N_VGetArrayPointer(ydot));
        return 0;
    }
    static int pitch_root(realtype t, N_Vector y, realtype* g, void* user) {
        const auto* self = static_cast<const Plant*>(user);
        double pitch_rad = N_VGetArrayPointer(y)[1];
        if (self->split_angles_) pitch_rad += self->held(t).theta_B_rad(1);
        g[0] = self->options_.max_abs_pitch_rad - std::abs(pitch_rad);
        return 0;
    }
    static void error_handler(int /*code*/, const char* module, const char* function, char* msg, void* data) {
        auto* c = static_cast<Plant::Cvode*>(data);
        c->last_message = std::string(module) + "::" + function + ": " + msg;
    }
};

namespace {

void check(int rc, const char* call, const std::string& detail) {
    if (rc < 0) {
        throw SundialsError(call, rc, detail);
    }
}

template <typename T>
T* check_ptr(T* p, const char* call) {
    if (p == nullptr) {
        throw SundialsError(call, -1, "returned NULL (out of memory or bad argument)");
    }
    return p;
}

}  // namespace

Plant::Plant(const VehicleParameters& params, const SolverOptions& options)
    : model_(params),
      options_(options),
      cvode_(std::make_unique<Cvode>()),
      continuous_(options.integration == Integration::kContinuous),
      split_angles_(continuous_ && options.split_angles) {
    if (!(options.rtol > 0.0) || !(options.atol > 0.0) || options.max_steps <= 0 ||
        !(options.max_abs_pitch_rad > 0.0 && options.max_abs_pitch_rad < std::numbers::pi / 2) ||
        !(options.rebase_held_rate_radps > 0.0) || !(options.rebase_held_angle_rad > 0.0)) {
        throw std::invalid_argument(
            "SolverOptions: rtol, atol, max_steps, rebase_held_rate_radps and rebase_held_angle_rad must be > 0 and "
            "max_abs_pitch_rad in (0, pi/2)");
    }
    SUNContext ctx = nullptr;
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create", "");
    cvode_->ctx.reset(ctx);
    const int n = continuous_ ? kBodyStates : 6 + model_.rotor_count();
    cvode_->y.reset(check_ptr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
    N_VConst(0.0, cvode_->y.get());
    if (continuous_) {
        // The fused vector operations (one call for a linear combination
        // instead of one per term) take about a quarter off CVODE's cost on
        // a 6-vector (docs/performance.md). Not in kRestart, which stays
        // bit-for-bit the path it was.
        check(N_VEnableFusedOps_Serial(cvode_->y.get(), SUNTRUE), "N_VEnableFusedOps_Serial", "");
        // After the fused operations are enabled, and before CVodeInit
        // clones y into CVODE's own vectors, which inherit the table.
        if (options.fixed_length_vector_ops && !detail::use_fixed_length_ops(cvode_->y.get())) {
            throw SundialsError("N_Vector", 0, "no fixed-length operations for a vector of length " + std::to_string(n));
        }
    }
    const int lmm = options.method == Method::kBdf ? CV_BDF : CV_ADAMS;
    cvode_->mem.reset(check_ptr(CVodeCreate(lmm, ctx), "CVodeCreate"));
    void* mem = cvode_->mem.get();
    check(CVodeSetErrHandlerFn(mem, &Callbacks::error_handler, cvode_.get()), "CVodeSetErrHandlerFn", "");
    CVRhsFn rhs = split_angles_ ? &Callbacks::rhs_body_angle : continuous_ ? &Callbacks::rhs_body : &Callbacks::rhs;
    check(CVodeInit(mem, rhs, 0.0, cvode_->y.get()), "CVodeInit", cvode_->last_message);
    check(CVodeSStolerances(mem, options.rtol, options.atol), "CVodeSStolerances", cvode_->last_message);
    check(CVodeSetUserData(mem, this), "CVodeSetUserData", "");
    check(CVodeSetMaxNumSteps(mem, options.max_steps), "CVodeSetMaxNumSteps", "");
    if (options.method == Method::kBdf) {
        cvode_->A.reset(check_ptr(SUNDenseMatrix(n, n, ctx), "SUNDenseMatrix"));
        cvode_->ls.reset(check_ptr(SUNLinSol_Dense(cvode_->y.get(), cvode_->A.get(), ctx), "SUNLinSol_Dense"));
        check(CVodeSetLinearSolver(mem, cvode_->ls.get(), cvode_->A.get()), "CVodeSetLinearSolver",
              cvode_->last_message);
    } else {
        // Adams on a non-stiff problem: fixed-point iteration needs no Jacobian.
        cvode_->nls.reset(check_ptr(SUNNonlinSol_FixedPoint(cvode_->y.get(), 0, ctx), "SUNNonlinSol_FixedPoint"));
        check(CVodeSetNonlinearSolver(mem, cvode_->nls.get()), "CVodeSetNonlinearSolver", cvode_->last_message);
    }
    check(CVodeRootInit(mem, 1, &Callbacks::pitch_root), "CVodeRootInit", cvode_->last_message);
    // Only an approach toward the singularity (g falling through 0) counts.
    int direction = -1;
    check(CVodeSetRootDirection(mem, &direction), "CVodeSetRootDirection", "");
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn", "");
}

Plant::~Plant() = default;

void Plant::reset(const State& initial, double t0_s) {
    if (initial.rotor_count != model_.rotor_count()) {
        throw std::invalid_argument("Plant::reset: the state has " + std::to_string(initial.rotor_count) +
                                    " rotors, the airframe " + std::to_string(model_.rotor_count()));
    }
    state_ = initial;
    t_s_ = t0_s;
    applied_cmd_ = RotorVec::Zero();
    // The ESC starts out holding the speeds it was given.
    esc_output_cmd_ = RotorVec::Zero();
    for (int i = 0; i < model_.rotor_count(); ++i) esc_output_cmd_(i) = model_.cmd_for_speed(initial.rotor_speed_radps(i));
    total_ = SolverStats{};
    initialised_ = true;
    needs_reinit_ = true;
}

void Plant::begin_segment(double t0_s) {
    // The rotors start where the previous segment's closed form left them
    // (state_ holds them at t0_s), so their speeds are continuous.
    const Held h = rebase_held_rate_ ? Held{} : held(t0_s);
    motors_.omega_held0_B_radps = h.omega_B_radps;
    motors_.theta_held0_B_rad = h.theta_B_rad;
    motors_.disturbance_accel_B_radps2 = model_.inertia_inv_per_kgm2() * disturbance_;
    motors_.t0_s = t0_s;
    motors_.w0_radps = state_.rotor_speed_radps;
    motors_.target_radps = target_speed_;
    motors_.rotor_count = model_.rotor_count();
    for (int i = 0; i < model_.rotor_count(); ++i) {
        motors_.rate_per_s(i) = model_.lag_rate_per_s(target_speed_(i), state_.rotor_speed_radps(i));
        motors_.accel_per_w2[static_cast<std::size_t>(i)] = model_.rotor_accel_per_w2(i);
    }
    if (split_angles_) motors_.fold();
}

Plant::Held Plant::held(double t_s) const {
    Held h;
    if (split_angles_) {
        motors_.held_at(t_s, h.omega_B_radps, h.theta_B_rad);
    } else {
        h.omega_B_radps = motors_.omega_held_at(t_s);
    }
    return h;
}

StepResult Plant::step(double dt_s, const Inputs& in, SampleSink* sink) {
    if (!initialised_) {
        State rest;
        rest.rotor_count = model_.rotor_count();
        reset(rest);
    }
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
        throw std::invalid_argument("Plant::step: dt_s must be a positive finite number");
    }
    StepResult result;
    if (std::abs(state_.euler_rad(1)) >= options_.max_abs_pitch_rad) {
        result.status = StepStatus::kSingularityApproach;
        result.t_s = t_s_;
        result.state = state_;
        return result;
    }
    // Zero-order hold: ESC stage evaluated once for the whole period.
    applied_cmd_ = model_.apply_esc(in.esc_cmd, applied_cmd_, dt_s);
    disturbance_ = in.disturbance_torque_B_Nm.allFinite() ? in.disturbance_torque_B_Nm : Vec3::Zero();
    const double t_end = t_s_ + dt_s;
    const double esc_delay_s = model_.params().esc_delay_s;
    if (esc_delay_s > 0.0 && !(esc_delay_s < dt_s)) {
        throw std::invalid_argument("Plant::step: esc_delay_s (" + std::to_string(esc_delay_s) +
                                    " s) must be shorter than the control period (" + std::to_string(dt_s) + " s)");
    }
    if (esc_delay_s > 0.0) {
        // The ESC still outputs the previous command until the delay is over.
        target_speed_ = model_.target_speed_radps(esc_output_cmd_);
        if (!integrate_to(t_s_ + esc_delay_s, sink, result)) return result;
    }
    esc_output_cmd_ = applied_cmd_;
    target_speed_ = model_.target_speed_radps(applied_cmd_);
    integrate_to(t_end, sink, result);
    return result;
}

State Plant::clean(const double* x, double t_s) const {
    State next;
    next.rotor_count = model_.rotor_count();
    if (continuous_) {
        for (int k = 0; k < 3; ++k) {
            next.euler_rad(k) = x[k];
            next.omega_B_radps(k) = x[3 + k];
        }
        next.rotor_speed_radps = motors_.speed_at(t_s);
        const Held h = held(t_s);
        next.omega_B_radps += h.omega_B_radps;
        if (split_angles_) next.euler_rad += h.theta_B_rad;
    } else {
        next = unpack(x, model_.rotor_count());
    }
    // The lag converges monotonically toward a target within [0, limit]; clip
    // the integrator's tiny overshoots so the limit holds exactly.
    for (int i = 0; i < next.rotor_count; ++i) {
        next.rotor_speed_radps(i) = std::clamp(next.rotor_speed_radps(i), 0.0, model_.params().rotor_speed_limit_radps);
    }
    double xs[State::kMaxSize];
    pack(next, xs);
    for (int k = 0; k < next.size(); ++k) {
        if (!std::isfinite(xs[k])) {
            throw SundialsError("CVode", 0, "state became non-finite at t = " + std::to_string(t_s));
        }
    }
    return next;
}

bool Plant::integrate_to(double t_b_s, SampleSink* sink, StepResult& result) {
    void* mem = cvode_->mem.get();
    N_Vector y = cvode_->y.get();
    if (continuous_) {
        // The rotor inputs are continuous in time, so CVODE's history stays
        // valid across the boundary; only a new state (reset) or a jump in the
        // model itself (a fault changing the health or the payload) restarts
        // it. The held disturbance torque may step at a boundary: CVODE's
        // error test sees that step and shortens its steps there.
        // omega_B = z + omega_held: both grow like the integral of the
        // torques while their sum stays small, and CVODE's relative tolerance
        // applies to z. Past a bound the split is re-based (omega_held = 0),
        // which restarts CVODE like a reset.
        // theta_held is zero without the angle split.
        const Held h = held(t_s_);
        const bool rebase = h.omega_B_radps.cwiseAbs().maxCoeff() > options_.rebase_held_rate_radps ||
                            h.theta_B_rad.cwiseAbs().maxCoeff() > options_.rebase_held_angle_rad;
        const bool reinit = needs_reinit_ || rebase || model_.revision() != model_revision_;
        rebase_held_rate_ = reinit;
        begin_segment(t_s_);
        if (reinit) {
            double* x = N_VGetArrayPointer(y);
            for (int k = 0; k < 3; ++k) {
                x[k] = state_.euler_rad(k);
                x[3 + k] = state_.omega_B_radps(k);
            }
            check(CVodeReInit(mem, t_s_, y), "CVodeReInit", cvode_->last_message);
            counted_ = SolverStats{};
            needs_reinit_ = false;
            ++result.stats.restarts;
            ++total_.restarts;
            model_revision_ = model_.revision();
        }
    } else {
        pack(state_, N_VGetArrayPointer(y));
        // The inputs changed, so the multistep history is invalid: re-initialise.
        check(CVodeReInit(mem, t_s_, y), "CVodeReInit", cvode_->last_message);
        counted_ = SolverStats{};
        ++result.stats.restarts;
        ++total_.restarts;
    }
    check(CVodeSetStopTime(mem, t_b_s), "CVodeSetStopTime", cvode_->last_message);
    realtype t_reached = t_s_;
    int rc = CV_SUCCESS;
    // Sample times within (t, t_b] are output points of the same segment:
    // CVODE interpolates them without restarting.
    constexpr double kSameTime_s = 1e-12;
    for (;;) {
        const double next = sink != nullptr ? sink->next_sample_s() : std::numeric_limits<double>::infinity();
        const bool sample = next <= t_b_s + kSameTime_s;
        const double tout = sample ? std::min(next, t_b_s) : t_b_s;
        rc = CVode(mem, tout, y, &t_reached, CV_NORMAL);
        check(rc, "CVode", cvode_->last_message);
        if (rc == CV_ROOT_RETURN) break;
        if (sample) sink->on_sample(next, clean(N_VGetArrayPointer(y), t_reached));
        if (tout >= t_b_s) break;
    }
    add_counters(result);

    state_ = clean(N_VGetArrayPointer(y), t_reached);
    t_s_ = t_reached;
    if (rc == CV_ROOT_RETURN) {
        // CVODE's internal time is past the root: a later step must restart.
        needs_reinit_ = true;
    }
    result.status = rc == CV_ROOT_RETURN ? StepStatus::kSingularityApproach : StepStatus::kOk;
    result.t_s = t_s_;
    result.state = state_;
    return rc != CV_ROOT_RETURN;
}

void Plant::add_counters(StepResult& result) {
    void* mem = cvode_->mem.get();
    // CVODE's counters run on from the last ReInit: add what is new.
    SolverStats now;
    check(CVodeGetNumSteps(mem, &now.steps), "CVodeGetNumSteps", "");
    check(CVodeGetNumRhsEvals(mem, &now.rhs_evals), "CVodeGetNumRhsEvals", "");
    check(CVodeGetNumErrTestFails(mem, &now.error_test_failures), "CVodeGetNumErrTestFails", "");
    check(CVodeGetNumNonlinSolvConvFails(mem, &now.nonlinear_convergence_failures), "CVodeGetNumNonlinSolvConvFails",
          "");
    const auto add = [](SolverStats& to, const SolverStats& a, const SolverStats& b) {
        to.steps += a.steps - b.steps;
        to.rhs_evals += a.rhs_evals - b.rhs_evals;
        to.error_test_failures += a.error_test_failures - b.error_test_failures;
        to.nonlinear_convergence_failures += a.nonlinear_convergence_failures - b.nonlinear_convergence_failures;
    };
    add(result.stats, now, counted_);
    add(total_, now, counted_);
    counted_ = now;
}

}  // namespace hilbench::plant
