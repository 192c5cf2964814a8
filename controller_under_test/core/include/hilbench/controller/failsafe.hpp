#pragma once
// Input safety for the controllers (defined and documented failsafe).
// A measurement that is non-finite, out of range, or stale (the node says so)
// never reaches the control law. The last safe command is held for
// hold_periods samples, then every motor goes to idle (esc_min). The flags
// are raised in the status frame. When valid inputs return after idle, the
// controller is reset before it runs again, so no stale state is used.
#include <cstdint>

#include "hilbench/controller/cascade.hpp"

namespace hilbench::controller {

enum : std::uint8_t {
    kFlagInputNonFinite = 1u << 0,
    kFlagInputStale = 1u << 1,
    kFlagInputOutOfRange = 1u << 2,
    kFlagFailsafeHold = 1u << 3,
    kFlagFailsafeIdle = 1u << 4,
    kFlagOutputSaturated = 1u << 6,
};

struct FailsafeConfig {
    std::uint16_t hold_periods = 3;               // samples to hold the last safe command
    Scalar max_abs_angle_rad = Scalar(1.5708);    // |roll|, |pitch| <= pi/2; |yaw| <= pi + margin
    Scalar max_abs_rate_radps = Scalar(30);
    Scalar idle_esc = Scalar(0);                  // command in idle (normally esc_min)
};

// Classifies one measurement/setpoint pair; 0 = usable.
std::uint8_t check_inputs(const Measurement& m, const Setpoint& sp, const FailsafeConfig& c);

template <typename Controller>
class Failsafe {
public:
    void configure(const FailsafeConfig& c) { c_ = c; }
    // `fresh` is false when the node saw no new sensor set in time. With
    // rate_ref (rate mode), the inner loop alone tracks p*, q*, r*.
    Command update(Controller& ctrl, const Measurement& m, const Setpoint& sp, bool fresh, std::uint8_t& flags,
                   const Scalar (*rate_ref_radps)[3] = nullptr) {
        flags = check_inputs(m, sp, c_);
        if (!fresh) {
            flags |= kFlagInputStale;
        }
        if (flags == 0) {
            if (idle_) {
                ctrl.reset(m);
                idle_ = false;
            }
            bad_ = 0;
            last_ = rate_ref_radps != nullptr ? ctrl.update_with_rate_ref(m, sp, *rate_ref_radps) : ctrl.update(m, sp);
            has_last_ = true;
            if (last_.saturated) {
                flags |= kFlagOutputSaturated;
            }
            return last_;
        }
        if (bad_ < 0xFFFFu) {
            ++bad_;
        }
        if (has_last_ && bad_ <= c_.hold_periods && !idle_) {
            flags |= kFlagFailsafeHold;
            return last_;
        }
        idle_ = true;
        flags |= kFlagFailsafeIdle;
        Command idle;
        for (auto& motor : idle.motor) {
            motor = c_.idle_esc;
        }
        return idle;
    }
    [[nodiscard]] bool idle() const { return idle_; }

private:
    FailsafeConfig c_;
    Command last_;
    bool has_last_ = false;
    bool idle_ = false;
    std::uint16_t bad_ = 0;
};

}  // namespace hilbench::controller
