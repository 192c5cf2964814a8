#include "run/dronecan_vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hilbench/common/clock.hpp"

namespace hilbench::bench {

namespace dc = can::dronecan;

namespace {

constexpr double kGravity_mps2 = 9.80665;
// A fixed, illustrative geomagnetic field in NED, gauss: 0.19 Ga north and
// 0.44 Ga down, the size and inclination (about 66 deg) of mid-latitude
// Europe's (NOAA/BGS World Magnetic Model). It is not a location.
constexpr double kField_NED_Ga[3] = {0.19, 0.0, 0.44};
// The International Standard Atmosphere at sea level (ISO 2533).
constexpr double kIsaPressure_Pa = 101325.0;
constexpr double kIsaTemperature_K = 288.15;
constexpr double kEscTemperature_K = 298.15;
// Node slots: the ESCs first (0 .. escs - 1), then the sensors.
constexpr std::size_t kNodeStatusImu = plant::kMaxRotors, kNodeStatusMag = kNodeStatusImu + 1,
                      kNodeStatusBaro = kNodeStatusImu + 2, kNodeStatusGnss = kNodeStatusImu + 3;

std::uint8_t next_tid(std::uint8_t& tid) {
    const std::uint8_t t = tid;
    tid = static_cast<std::uint8_t>((tid + 1U) & 0x1FU);
    return t;
}

// R_BW (world NED to body FRD) of ZYX Euler angles, applied to v.
void world_to_body(const plant::Vec3& euler, const double v[3], double out[3]) {
    const double cf = std::cos(euler(0)), sf = std::sin(euler(0));
    const double ct = std::cos(euler(1)), st = std::sin(euler(1));
    const double cp = std::cos(euler(2)), sp = std::sin(euler(2));
    const double r[3][3] = {{ct * cp, ct * sp, -st},
                            {sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct},
                            {cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct}};
    for (int i = 0; i < 3; ++i) out[i] = r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2];
}

}  // namespace

bool DroneCanVehicle::Schedule::due(double t_s) {
    if (period_s <= 0) return false;
    // Once per period at most: a rate above the control rate is published
    // every control period.
    if (t_s + 1e-9 < next_s) return false;
    next_s += period_s;
    if (next_s <= t_s) next_s = t_s + period_s;
    return true;
}

DroneCanVehicle::DroneCanVehicle(const Scenario& s, const plant::VehicleParameters& vp, FaultInjector& bus, RunRecord& rec)
    : s_(s),
      d_(s.dronecan),
      vp_(vp),
      bus_(bus),
      rec_(rec),
      command_rx_(dc::kRawCommand, static_cast<std::uint8_t>(s.dronecan.controller_node)),
      arming_rx_(dc::kArmingStatus, static_cast<std::uint8_t>(s.dronecan.controller_node)),
      status_rx_(dc::kNodeStatus, static_cast<std::uint8_t>(s.dronecan.controller_node)),
      imu_mirror_(dc::kRawImu, static_cast<std::uint8_t>(s.dronecan.imu_node)) {
    const auto period = [](double hz) { return hz > 0 ? 1.0 / hz : 0.0; };
    esc_status_.period_s = period(d_.esc_status_rate_hz);
    node_status_.period_s = period(d_.node_status_rate_hz);
    mag_.period_s = period(d_.mag_rate_hz);
    baro_.period_s = period(d_.baro_rate_hz);
    temperature_.period_s = period(d_.temperature_rate_hz);
    gnss_.period_s = period(d_.gnss_rate_hz);
    // The ESCs start armed with the hover command the plant starts at: the
    // first command is due within command_timeout_s of the start.
    last_command_s_.fill(0.0);
    sum_.controller_node = static_cast<std::uint64_t>(d_.controller_node);
    bus_.tap_wire(true);
}

bool DroneCanVehicle::send_frames(const can::Frame* f, std::size_t n, std::string& error) {
    for (std::size_t i = 0; i < n; ++i) {
        if (bus_.send(f[i]) != can::TransportStatus::kOk) {
            error = "send failed on " + bus_.name() + ": " + bus_.last_error();
            return false;
        }
    }
    return true;
}

template <class M>
bool DroneCanVehicle::send(dc::DataType type, std::uint8_t priority, int node, std::uint8_t& tid, const M& m,
                           std::string& error) {
    can::Frame frames[dc::kMaxFrames];
    std::size_t n = 0;
    const dc::MessageId id{priority, type.id, static_cast<std::uint8_t>(node)};
    if (dc::encode_message(id, type, next_tid(tid), m, frames, dc::kMaxFrames, n) != dc::Status::kOk) {
        error = "internal: a DroneCAN transfer of type " + std::to_string(type.id) + " did not encode";
        return false;
    }
    ++sum_.published_transfers;
    return send_frames(frames, n, error);
}

bool DroneCanVehicle::publish_esc_status(const plant::State& x, const plant::RotorVec& esc_cmd, std::string& error) {
    // The battery: I = sum P_i / (eta V), V = V_oc - R I (the smaller root
    // of R I^2 - V_oc I + P/eta = 0; a load past the battery's maximum
    // power gives V_oc / 2).
    double p_shaft_W[plant::kMaxRotors] = {};
    double p_total_W = 0;
    for (int r = 0; r < d_.escs; ++r) {
        const double w = std::abs(x.rotor_speed_radps(r));
        p_shaft_W[r] = vp_.torque_coeff_Nm_per_radps2 * w * w * w;
        p_total_W += p_shaft_W[r] / d_.esc_efficiency;
    }
    const double voc = d_.battery_voltage_V, rint = d_.battery_resistance_ohm;
    double i_total_A = p_total_W / voc;
    if (rint > 0) {
        const double disc = voc * voc - 4 * rint * p_total_W;
        i_total_A = disc > 0 ? (voc - std::sqrt(disc)) / (2 * rint) : voc / (2 * rint);
    }
    const double v_bus = voc - rint * i_total_A;
    for (std::size_t e = 0; e < static_cast<std::size_t>(d_.escs); ++e) {
        const int r = d_.esc_rotor[e];
        dc::EscStatus st;
        st.error_count = timed_out_[e] ? 1U : 0U;
        st.voltage_V = static_cast<float>(v_bus);
        st.current_A = static_cast<float>(v_bus > 0 ? p_shaft_W[r] / d_.esc_efficiency / v_bus : 0.0);
        st.temperature_K = static_cast<float>(kEscTemperature_K);
        st.rpm = static_cast<std::int32_t>(std::lround(x.rotor_speed_radps(r) * 60.0 / (2.0 * M_PI)));
        st.power_rating_pct = static_cast<std::uint8_t>(std::clamp(std::lround(esc_cmd(r) * 100.0), 0L, 100L));
        st.esc_index = static_cast<std::uint8_t>(e);
        if (!send(dc::kEscStatus, dc::kPriorityEscStatus, d_.esc_node_first + static_cast<int>(e), tid_esc_[e], st, error)) {
            return false;
        }
    }
    return true;
}

bool DroneCanVehicle::publish_node_status(double t_s, std::string& error) {
    // The ESCs, then the IMU, mag, baro and GNSS.
    const auto escs = static_cast<std::size_t>(d_.escs);
    const int sensors[4] = {d_.imu_node, d_.mag_node, d_.baro_node, d_.gnss_node};
    for (std::size_t i = 0; i < escs + 4; ++i) {
        const std::size_t slot = i < escs ? i : kNodeStatusImu + (i - escs);
        const int node = i < escs ? d_.esc_node_first + static_cast<int>(i) : sensors[i - escs];
        dc::NodeStatus ns;
        ns.uptime_s = static_cast<std::uint32_t>(t_s);
        // An ESC that stopped its motor for want of commands says so.
        ns.health = i < escs && timed_out_[i] ? dc::kHealthWarning : dc::kHealthOk;
        ns.mode = dc::kModeOperational;
        if (!send(dc::kNodeStatus, dc::kPriorityNodeStatus, node, tid_node_status_[slot], ns, error)) return false;
    }
    return true;
}

bool DroneCanVehicle::publish_air_data(double t_s, const plant::State& x, std::string& error) {
    if (mag_.due(t_s)) {
        dc::MagneticFieldStrength2 m;
        double b[3];
        world_to_body(x.euler_rad, kField_NED_Ga, b);
        for (std::size_t i = 0; i < 3; ++i) m.field_ga[i] = static_cast<float>(b[i]);
        if (!send(dc::kMagneticFieldStrength2, dc::kPriorityAirData, d_.mag_node, tid_mag_, m, error)) return false;
    }
    if (baro_.due(t_s)) {
        dc::StaticPressure p;
        p.pressure_Pa = static_cast<float>(kIsaPressure_Pa);
        if (!send(dc::kStaticPressure, dc::kPriorityAirData, d_.baro_node, tid_baro_, p, error)) return false;
    }
    if (temperature_.due(t_s)) {
        dc::StaticTemperature st;
        st.temperature_K = static_cast<float>(kIsaTemperature_K);
        if (!send(dc::kStaticTemperature, dc::kPriorityAirData, d_.baro_node, tid_temp_, st, error)) return false;
    }
    if (gnss_.due(t_s)) {
        dc::Fix2 f;
        f.timestamp_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
        f.status = 3;  // 3D fix
        f.sats_used = 12;
        f.pdop = 1.2F;
        if (!send(dc::kFix2, dc::kPriorityFix2, d_.gnss_node, tid_gnss_, f, error)) return false;
    }
    return true;
}

bool DroneCanVehicle::send_reference(const StepRequest& req, const VehicleReference& ref, std::string& error) {
    // As the bench protocol sends it: the setpoint, then BENCH_SYNC with the
    // mode and throttle (dronecan_binding.hpp).
    can::Frame f[2];
    const bool ok_sp = ref.rate_mode
                           ? can::encode(can::RateSetpoint{ref.roll_rate_radps, ref.pitch_rate_radps, ref.yaw_rate_radps},
                                         req.counter, f[0]) == can::CodecStatus::kOk
                           : can::encode(can::Setpoint{ref.roll_rad, ref.pitch_rad, ref.yaw_rate_radps}, req.counter,
                                         f[0]) == can::CodecStatus::kOk;
    const bool ok_sync =
        can::encode(can::BenchSync{req.step, ref.mode, std::clamp(ref.throttle, 0.0, 1.0)}, f[1]) == can::CodecStatus::kOk;
    if (!ok_sp) rec_.on_unencodable(req.t_s);
    if (!ok_sync) rec_.on_unencodable(req.t_s);
    if (ok_sp && !send_frames(&f[0], 1, error)) return false;
    return !ok_sync || send_frames(&f[1], 1, error);
}

bool DroneCanVehicle::send_imu(StepRequest& req, const plant::Measurement& meas, std::string& error) {
    // Its frames are judged as they reach the wire (pure lockstep): what
    // went before is not.
    (void)bus_.take_wire_tx();
    dc::RawImu imu;
    imu.timestamp_us = static_cast<std::uint64_t>(std::llround(req.t_s * 1e6));
    imu.integration_interval_s = static_cast<float>(s_.dt_s);
    // A vehicle that holds its position reads gravity's direction: the
    // plant has no translational state (docs/dronecan.md).
    const double g_NED[3] = {0, 0, -kGravity_mps2};
    double f_B[3];
    world_to_body(meas.euler_rad, g_NED, f_B);
    for (std::size_t i = 0; i < 3; ++i) {
        const double w = meas.omega_B_radps(static_cast<int>(i));
        imu.rate_gyro_latest_radps[i] = static_cast<float>(w);
        imu.rate_gyro_integral_rad[i] = static_cast<float>(w * s_.dt_s);
        imu.accelerometer_latest_mps2[i] = static_cast<float>(f_B[i]);
        imu.accelerometer_integral_mps[i] = static_cast<float>(f_B[i] * s_.dt_s);
    }
    imu_tid_sent_ = tid_imu_;
    fate_ = ImuFate::kPending;
    req.t_send_ns = clock::realtime_ns();  // latency is measured from here
    if (!send(dc::kRawImu, dc::kPriorityRawImu, d_.imu_node, tid_imu_, imu, error)) return false;
    ++sum_.imu_transfers_sent;
    return true;
}

bool DroneCanVehicle::publish(StepRequest& req, const plant::Measurement& meas, const VehicleReference& ref,
                              const plant::State& x, const plant::RotorVec& esc_cmd, std::string& error) {
    last_t_s_ = req.t_s;
    // The simulated nodes' due messages first: the controller answers the
    // RawIMU that ends the period's sending.
    if (esc_status_.due(req.t_s) && !publish_esc_status(x, esc_cmd, error)) return false;
    if (node_status_.due(req.t_s) && !publish_node_status(req.t_s, error)) return false;
    return publish_air_data(req.t_s, x, error) && send_reference(req, ref, error) && send_imu(req, meas, error);
}

void DroneCanVehicle::consume_tap() {
    for (const can::Frame& f : bus_.take_wire_tx()) {
        if (imu_mirror_.accept(f) != dc::Status::kOk) continue;
        // The controller answers every RawIMU transfer it completes and
        // decodes (a corrupted start frame can end a transfer too short).
        dc::RawImu imu;
        if (dc::decode(imu_mirror_.payload(), imu_mirror_.size(), imu) != dc::Status::kOk) continue;
        ++answers_due_;
        if (imu_mirror_.transfer_id() == imu_tid_sent_) fate_ = ImuFate::kDelivered;
    }
}

void DroneCanVehicle::resolve(bool completed, StepAnswer& a) {
    if (answers_due_ > 0) --answers_due_;
    if (expected_tid_) expected_tid_ = static_cast<std::uint8_t>((*expected_tid_ + 1U) & 0x1FU);
    a.got_motor_frames = completed ? a.want_motor_frames : 0;
    a.got = completed ? 2 : 0;
    if (!completed) ++sum_.commands_lost;
}

bool DroneCanVehicle::answer_node_info(const can::Frame& f, std::string& error) {
    dc::ServiceId req;
    if (!dc::parse_service_id(f, req) || !req.request || req.type_id != dc::kGetNodeInfo.id ||
        req.source != d_.controller_node || f.len == 0 || (f.data[f.len - 1] & 0xC0U) != 0xC0U) {
        return false;  // not a whole GetNodeInfo request from the controller
    }
    const char* kind = nullptr;
    std::size_t status_index = 0;
    const int dest = req.destination;
    if (dest >= d_.esc_node_first && dest < d_.esc_node_first + d_.escs) {
        kind = "org.hilbench.esc";
        status_index = static_cast<std::size_t>(dest - d_.esc_node_first);
    } else if (dest == d_.imu_node) {
        kind = "org.hilbench.imu";
        status_index = kNodeStatusImu;
    } else if (dest == d_.mag_node) {
        kind = "org.hilbench.mag";
        status_index = kNodeStatusMag;
    } else if (dest == d_.baro_node) {
        kind = "org.hilbench.baro";
        status_index = kNodeStatusBaro;
    } else if (dest == d_.gnss_node) {
        kind = "org.hilbench.gnss";
        status_index = kNodeStatusGnss;
    } else {
        return false;  // a node the vehicle does not simulate
    }
    dc::NodeInfo info;
    info.status.uptime_s = static_cast<std::uint32_t>(last_t_s_);
    info.status.health = status_index < static_cast<std::size_t>(d_.escs) && timed_out_[status_index] ? dc::kHealthWarning
                                                                                                       : dc::kHealthOk;
    info.sw_major = 1;
    // The unique id: "hilbench" and the node id (every simulated node its own).
    const char tag[] = "hilbench";
    for (std::size_t i = 0; i < 8; ++i) info.hw_unique_id[i] = static_cast<std::uint8_t>(tag[i]);
    info.hw_unique_id[15] = static_cast<std::uint8_t>(dest);
    for (const char* c = kind; *c != '\0'; ++c) info.name[info.n_name++] = *c;
    std::uint8_t payload[dc::kMaxPayload];
    std::size_t n = 0;
    can::Frame frames[dc::kMaxFrames];
    std::size_t nf = 0;
    // The response keeps the request's priority and transfer id.
    const dc::ServiceId resp{req.priority, req.type_id, false, req.source, req.destination};
    if (dc::encode(info, payload, sizeof payload, n) != dc::Status::kOk ||
        dc::encode_service_transfer(resp, dc::kGetNodeInfo.signature, static_cast<std::uint8_t>(f.data[f.len - 1] & 0x1FU),
                                    payload, n, frames, dc::kMaxFrames, nf) != dc::Status::kOk) {
        error = "internal: a GetNodeInfo response did not encode";
        return true;
    }
    ++sum_.node_info_answered;
    if (!send_frames(frames, nf, error)) return true;
    ++sum_.published_transfers;
    return true;
}

void DroneCanVehicle::take_command(const can::Frame& f, const can::RxMeta& m, bool pure, StepAnswer& a) {
    if (pure) {
        if (!expected_tid_) expected_tid_ = tid_of(f);
        if (tid_of(f) != *expected_tid_ || answers_due_ == 0) {
            rec_.late_frames++;  // the rest of an answer already judged lost, or a repeat of one taken
            return;
        }
    }
    const dc::Status st = command_rx_.accept(f);
    if (st == dc::Status::kInProgress) return;
    if (st != dc::Status::kOk) {
        ++sum_.frames_refused;
        return;
    }
    dc::RawCommand rc;
    if (dc::decode(command_rx_.payload(), command_rx_.size(), rc) != dc::Status::kOk) {
        ++sum_.frames_refused;
        if (pure) resolve(false, a);
        return;
    }
    ++sum_.commands;
    // ESC e obeys cmd[e]; the ESCs a command does not reach hold theirs
    // until their timeout.
    for (std::size_t e = 0; e < static_cast<std::size_t>(d_.escs) && e < rc.n; ++e) {
        const int r = d_.esc_rotor[e];
        const int v = rc.cmd[e];
        if (v < 0) ++sum_.negative_commands;
        a.motors[r] = v <= 0 ? 0.0 : static_cast<double>(v) / dc::kRawCommandMax;
        a.late_motors[r] = a.motors[r];
        a.late_set[r] = true;
        last_command_s_[e] = last_t_s_;
    }
    a.t_answer_ns = rx_time_ns(m);
    if (pure) {
        resolve(true, a);
    } else {
        a.got_motor_frames = a.want_motor_frames;
        a.got = 2;
    }
}

void DroneCanVehicle::take_housekeeping(const can::Frame& f, std::uint16_t type_id) {
    if (type_id == dc::kArmingStatus.id) {
        if (arming_rx_.accept(f) != dc::Status::kOk) {
            ++sum_.frames_refused;
            return;
        }
        dc::ArmingStatus s;
        if (dc::decode(arming_rx_.payload(), arming_rx_.size(), s) != dc::Status::kOk) return;
        ++sum_.arming_status;
        sum_.armed_last = s.status;
        return;
    }
    if (status_rx_.accept(f) != dc::Status::kOk) {
        ++sum_.frames_refused;
        return;
    }
    dc::NodeStatus s;
    if (dc::decode(status_rx_.payload(), status_rx_.size(), s) != dc::Status::kOk) return;
    ++sum_.node_status;
    sum_.node_health_worst = std::max<std::uint64_t>(sum_.node_health_worst, s.health);
    if (s.health != dc::kHealthOk) ++sum_.node_health_not_ok;
}

void DroneCanVehicle::take_frame(const can::Frame& f, const can::RxMeta& m, bool pure, StepAnswer& a) {
    std::string service_error;
    if (answer_node_info(f, service_error)) {
        a.heard = true;
        if (!service_error.empty()) rec_.warnings.push_back(service_error);
        return;
    }
    dc::MessageId id;
    if (!dc::parse_message_id(f, id) || id.source != d_.controller_node) {
        ++sum_.foreign_frames;
        rec_.foreign_rx++;
        return;
    }
    a.heard = true;
    if (id.type_id == dc::kRawCommand.id) {
        take_command(f, m, pure, a);
    } else if (id.type_id == dc::kArmingStatus.id || id.type_id == dc::kNodeStatus.id) {
        take_housekeeping(f, id.type_id);
    } else {
        ++sum_.foreign_frames;
        rec_.foreign_rx++;
    }
}

bool DroneCanVehicle::collect(const ExchangePolicy& p, const StepRequest& req, StepAnswer& a, std::string& error) {
    const bool pure = p.pure_lockstep();
    ReadPacer pacer(p, p.deadline(req.period_end));
    bool first = true;
    for (;;) {
        if (pure) {
            consume_tap();
            // The first read releases a frame a reorder held back for the
            // wait; after it, a RawIMU not yet whole on the wire never will be.
            if (!first && fate_ == ImuFate::kPending && !bus_.holding_tx()) {
                fate_ = ImuFate::kLost;
                ++sum_.imu_transfers_lost;
            }
            // An answer whose frame a fault destroyed, corrupted or reordered is lost.
            for (const can::Frame& f : bus_.take_rx_touched()) {
                dc::MessageId id;
                if (!dc::parse_message_id(f, id) || id.source != d_.controller_node || id.type_id != dc::kRawCommand.id) {
                    continue;
                }
                if (!expected_tid_) expected_tid_ = tid_of(f);
                if (tid_of(f) == *expected_tid_ && answers_due_ > 0) resolve(false, a);
            }
            // Every answer due is in (or lost): the last one is this period's.
            if (fate_ == ImuFate::kLost && answers_due_ == 0) {
                a.sync_lost = true;
                break;
            }
            if (fate_ == ImuFate::kDelivered && answers_due_ == 0) break;
        } else if (a.answered() && p.ends_when_answered()) {
            break;
        }
        // Pure lockstep's first read does not wait: it releases what a
        // reorder held back for the wait.
        can::Frame f;
        can::RxMeta m;
        const ReadResult r = pacer.read((first && pure) || bus_.frame_waiting(), bus_, rec_, f, m, error);
        first = false;
        if (r == ReadResult::kExpired) {
            a.gave_up = pure;
            break;
        }
        if (r == ReadResult::kDone) break;
        if (r == ReadResult::kFailed) return false;
        if (r == ReadResult::kAgain) continue;
        if (!f.extended) {
            rec_.foreign_rx++;
            continue;
        }
        // A frame towards the controller that a read released (a delay
        // fell due) is on the wire before the answer it brings.
        if (pure) consume_tap();
        take_frame(f, m, pure, a);
    }
    return true;
}

void DroneCanVehicle::esc_timeouts(double t_s, plant::RotorVec& esc_cmd) {
    bool any = false;
    for (std::size_t e = 0; e < static_cast<std::size_t>(d_.escs); ++e) {
        const bool out = t_s - last_command_s_[e] > d_.command_timeout_s + 1e-9;
        if (out && !timed_out_[e]) ++sum_.command_timeouts;
        timed_out_[e] = out;
        if (out) {
            esc_cmd(d_.esc_rotor[e]) = 0.0;
            any = true;
        }
    }
    if (any) sum_.timed_out_s += s_.dt_s;
}

DroneCanSummary DroneCanVehicle::summary(double sim_s) const {
    DroneCanSummary s = sum_;
    s.command_rate_hz = sim_s > 0 ? static_cast<double>(s.commands) / sim_s : 0.0;
    return s;
}

}  // namespace hilbench::bench
