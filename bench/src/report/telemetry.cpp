#include "report/telemetry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>


namespace hilbench::bench::telemetry {

namespace {

std::uint64_t wall_now_ns() {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
}

// Simulated seconds to the log time's ns (rounded: t_s is k * dt).
std::uint64_t log_ns(double t_s) { return t_s > 0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0; }

Value num(double v) {
    Value x;
    x.number = v;
    return x;
}
Value integer(std::int64_t v) {
    Value x;
    x.integer = v;
    return x;
}
Value boolean(bool v) {
    Value x;
    x.boolean = v;
    return x;
}
Value text(std::string_view v) {
    Value x;
    x.text = v;
    return x;
}
Value array(const double* a, int n) {
    Value x;
    x.array = a;
    x.array_n = n;
    return x;
}

// One entry of a checks list (/checks, /verdict), after a comma unless it is
// the first; false when it did not fit (nothing appended).
bool append_check_entry(std::string& list, const std::string& name, bool passed, double value, double limit,
                        const std::string& unit) {
    char b[kMaxMessage];
    const Value v[] = {text(name), boolean(passed), num(value), num(limit), text(unit)};
    const std::size_t n = format_message(check_entry(), v, b, sizeof b);
    if (n == 0) return false;
    if (list.size() > 1) list += ',';
    list.append(b, n);
    return true;
}

}  // namespace

std::unique_ptr<Recorder> Recorder::create(const std::string& mcap_path, live::Server* live, bool overwrite,
                                           const std::string& scenario, std::vector<CheckLabel> checks,
                                           std::string& error) {
    std::unique_ptr<Recorder> r(new Recorder());
    r->live_ = live;
    r->scenario_ = scenario;
    r->checks_ = std::move(checks);
    if (!mcap_path.empty()) {
        mcap::WriterOptions o;
        o.library = "hilbench";
        r->mcap_ = mcap::Writer::create(mcap_path, overwrite, o, error);
        if (!r->mcap_) return nullptr;
        for (std::size_t i = 0; i < kChannels; ++i) {
            const ChannelDef& c = channel(i);
            const std::uint16_t schema = r->mcap_->add_schema(c.schema_name, "jsonschema", json_schema(c));
            r->channel_ids_[i] = r->mcap_->add_channel(schema, c.topic, "json");
        }
        if (!r->mcap_->ok()) {
            error = r->mcap_->error();
            return nullptr;
        }
    }
    r->ring_ = std::make_unique<Sample[]>(kRingSlots);
    r->thread_ = std::thread([p = r.get()] { p->run(); });
    return r;
}

void Recorder::emit(Channel c, std::uint64_t log_ns, std::uint64_t wall_ns, const char* data, std::size_t n) {
    if (mcap_) mcap_->write_message(channel_ids_[static_cast<std::size_t>(c)], log_ns, wall_ns, data, n);
    if (live_ != nullptr) live_->publish(c, log_ns, data, n);
}

Recorder::~Recorder() {
    if (!closed_) close(0, "incomplete", -1, "the run's outputs were closed before it finished", {}, false);
}

Recorder::Sample& Recorder::claim() {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_seen_ >= kRingSlots) {
        tail_seen_ = tail_.load(std::memory_order_acquire);
        // Full: wait for the recorder (it never waits for the loop).
        if (h - tail_seen_ >= kRingSlots) {
            ++ring_waits_;
            while (h - tail_seen_ >= kRingSlots) {
                std::this_thread::yield();
                tail_seen_ = tail_.load(std::memory_order_acquire);
            }
        }
    }
    return ring_[h % kRingSlots];
}

void Recorder::publish() { head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release); }

void Recorder::period(const Row& r, const PeriodTelemetry& tm) {
    Sample& s = claim();
    s.kind = SampleKind::kPeriod;
    s.wall_ns = wall_now_ns();
    s.period.row = r;
    s.period.timing = tm;
    publish();
}

void Recorder::frame(double t_s, std::int64_t wall_us, bool tx, const can::Frame& f, bool error_frame) {
    Sample& s = claim();
    s.kind = SampleKind::kFrame;
    s.wall_ns = static_cast<std::uint64_t>(wall_us) * 1000u;
    s.frame.t_s = t_s;
    s.frame.frame = f;
    s.frame.tx = tx;
    s.frame.error_frame = error_frame;
    publish();
}

void Recorder::event(double t_s, const std::string& kind, bool start, const std::string& detail) {
    Sample& s = claim();
    s.kind = SampleKind::kEvent;
    s.wall_ns = wall_now_ns();
    EventSample& e = s.event;
    e.t_s = t_s;
    e.start = start;
    std::memset(e.text, 0, sizeof e.text);
    const std::size_t k = std::min(kind.size(), sizeof e.text / 2 - 1);
    std::memcpy(e.text, kind.data(), k);
    const std::size_t d = std::min(detail.size(), sizeof e.text - k - 2);
    std::memcpy(e.text + k + 1, detail.data(), d);
    publish();
}

void Recorder::sensed(double t_s, const double euler_deg[3], const double rate_dps[3]) {
    Sample& s = claim();
    s.kind = SampleKind::kSensed;
    s.wall_ns = wall_now_ns();
    s.sensed.t_s = t_s;
    std::copy(euler_deg, euler_deg + 3, s.sensed.euler_deg);
    std::copy(rate_dps, rate_dps + 3, s.sensed.rate_dps);
    publish();
}

void Recorder::checks(double t_s, const std::vector<CheckOutcome>& running) {
    const std::size_t n = std::min(running.size(), checks_.size());
    if (n == 0) return;
    for (std::size_t i = 0; i < n; ++i) {
        Sample& s = claim();
        s.kind = SampleKind::kCheck;
        s.wall_ns = wall_now_ns();
        s.check = CheckSample{t_s, running[i].value, running[i].limit, static_cast<std::uint32_t>(i), running[i].passed};
        publish();
    }
}

void Recorder::run() {
    for (;;) {
        const std::uint64_t t = tail_.load(std::memory_order_relaxed);
        if (t == head_seen_) {
            head_seen_ = head_.load(std::memory_order_acquire);
            if (t == head_seen_) {
                if (stop_.load(std::memory_order_acquire)) {
                    head_seen_ = head_.load(std::memory_order_acquire);
                    if (t == head_seen_) return;
                    continue;
                }
                std::this_thread::sleep_for(std::chrono::microseconds(200));
                continue;
            }
        }
        write(ring_[t % kRingSlots]);
        tail_.store(t + 1, std::memory_order_release);
    }
}

void Recorder::write(Channel c, double t_s, std::uint64_t wall_ns, const Value* values) {
    const std::size_t n = format_message(channel(c), values, buf_, sizeof buf_);
    if (n == 0) {
        if (error_.empty()) error_ = std::string("a ") + channel(c).topic + " message did not fit its buffer";
        return;
    }
    emit(c, log_ns(t_s), wall_ns, buf_, n);
}

void Recorder::write(const Sample& s) {
    if (s.kind == SampleKind::kFrame) {
        const FrameSample& f = s.frame;
        char hex[2 * can::kFdMaxLen + 1];
        static constexpr char kDigits[] = "0123456789ABCDEF";
        const std::size_t len = std::min<std::size_t>(f.frame.len, can::kFdMaxLen);
        for (std::size_t i = 0; i < len; ++i) {
            hex[2 * i] = kDigits[f.frame.data[i] >> 4];
            hex[2 * i + 1] = kDigits[f.frame.data[i] & 15];
        }
        const Value v[] = {num(f.t_s),
                           integer(static_cast<std::int64_t>(s.wall_ns / 1000u)),
                           text(f.tx ? "tx" : "rx"),
                           integer(f.frame.id),
                           boolean(f.frame.extended),
                           boolean(f.frame.fd),
                           boolean(f.error_frame),
                           text(std::string_view(hex, 2 * len))};
        write(Channel::kCan, f.t_s, s.wall_ns, v);
        return;
    }
    if (s.kind == SampleKind::kEvent) {
        const EventSample& e = s.event;
        const std::string_view kind(e.text);
        const std::string_view detail(e.text + kind.size() + 1);
        const Value v[] = {num(e.t_s), text(kind), text(e.start ? "start" : "end"), text(detail)};
        write(Channel::kEvents, e.t_s, s.wall_ns, v);
        return;
    }
    if (s.kind == SampleKind::kCheck) return write_check(s.check, s.wall_ns);
    if (s.kind == SampleKind::kSensed) {
        const SensedSample& m = s.sensed;
        const Value v[] = {num(m.t_s),         num(m.euler_deg[0]), num(m.euler_deg[1]), num(m.euler_deg[2]),
                           num(m.rate_dps[0]), num(m.rate_dps[1]),  num(m.rate_dps[2])};
        return write(Channel::kSensors, m.t_s, s.wall_ns, v);
    }
    write_period(s.period, s.wall_ns);
}

void Recorder::write_period(const PeriodSample& p, std::uint64_t wall_ns) {
    const Row& r = p.row;
    const double t = r.t_s;
    const Value att[] = {num(t), num(r.ref_deg[0]), num(r.euler_deg[0]), num(r.ref_deg[1]), num(r.euler_deg[1]),
                         num(r.ref_deg[2]), num(r.rate_dps[2]), num(r.euler_deg[2])};
    write(Channel::kAttitude, t, wall_ns, att);
    const Value rates[] = {num(t), num(r.rate_dps[0]), num(r.rate_dps[1]), num(r.rate_dps[2]),
                           num(r.rate_ref_dps[0]), num(r.rate_ref_dps[1]), num(r.ref_deg[2])};
    write(Channel::kRates, t, wall_ns, rates);
    const Value motors[] = {num(t), array(r.motor, r.rotors)};
    write(Channel::kMotors, t, wall_ns, motors);
    const Value rotors[] = {num(t), array(r.rotor_radps, r.rotors)};
    write(Channel::kRotors, t, wall_ns, rotors);
    const Value dist[] = {num(t), num(r.dist_Nm[0]), num(r.dist_Nm[1]), num(r.dist_Nm[2]),
                          num(r.dhat_Nm[0]), num(r.dhat_Nm[1]), num(r.dhat_Nm[2])};
    write(Channel::kDisturbance, t, wall_ns, dist);
    const Value status[] = {num(t), boolean(r.answered), integer(r.faults)};
    write(Channel::kStatus, t, wall_ns, status);
    const Value timing[] = {num(t), num(p.timing.answer_latency_us), num(p.timing.lateness_us),
                            boolean(p.timing.deadline_missed),
                            integer(static_cast<std::int64_t>(p.timing.deadline_misses))};
    write(Channel::kTiming, t, wall_ns, timing);
    // A chunk a simulated second: a killed run's file is readable up to there.
    if (t >= next_flush_s_) {
        if (mcap_) mcap_->flush_chunk();
        next_flush_s_ = std::floor(t) + 1.0;
    }
}

// One check's running value; the last of the set completes the message.
void Recorder::write_check(const CheckSample& c, std::uint64_t wall_ns) {
    if (c.index >= checks_.size()) return;
    const CheckLabel& l = checks_[c.index];
    if (c.index == 0) checks_list_ = "[";
    if (!append_check_entry(checks_list_, l.name, c.passed, c.value, c.limit, l.unit) && error_.empty()) {
        error_ = "the check " + l.name + " did not fit a /checks entry";
    }
    if (c.index + 1 < checks_.size()) return;
    checks_list_ += ']';
    const Value m[] = {num(c.t_s), text(checks_list_)};
    std::string msg(kMaxMessage + checks_list_.size(), '\0');
    const std::size_t len = format_message(channel(Channel::kChecks), m, msg.data(), msg.size());
    emit(Channel::kChecks, log_ns(c.t_s), wall_ns, msg.data(), len);
}

void Recorder::stop_thread() {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    thread_.join();
}

std::uint64_t Recorder::messages() const { return mcap_ ? mcap_->messages() : 0; }
std::uint64_t Recorder::bytes() const { return mcap_ ? mcap_->bytes_written() : 0; }

bool Recorder::close(double t_s, const std::string& verdict, int exit_code, const std::string& cause,
                     const std::vector<CheckOutcome>& checks, bool complete) {
    if (closed_) return error_.empty();
    closed_ = true;
    stop_thread();
    // The verdict and the checks, formatted here (once) on the caller's thread.
    std::string list = "[";
    for (const CheckOutcome& c : checks) append_check_entry(list, c.name, c.passed, c.value, c.limit, c.unit);
    list += ']';
    const Value v[] = {num(t_s), text(verdict), integer(exit_code), text(cause), text(list)};
    std::string msg(kMaxMessage + list.size() + cause.size() * 6, '\0');
    const std::size_t n = format_message(channel(Channel::kVerdict), v, msg.data(), msg.size());
    emit(Channel::kVerdict, log_ns(t_s), wall_now_ns(), msg.data(), n);
    if (!mcap_) return error_.empty();
    mcap_->write_metadata("hilbench.run", {{"scenario", scenario_},
                                           {"verdict", verdict},
                                           {"exit_code", std::to_string(exit_code)},
                                           {"cause", cause},
                                           {"complete", complete ? "true" : "false"}});
    mcap_->close();
    if (error_.empty() && !mcap_->ok()) error_ = mcap_->error();
    return error_.empty();
}

}  // namespace hilbench::bench::telemetry
