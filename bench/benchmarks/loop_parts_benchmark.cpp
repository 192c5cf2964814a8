// Per-period costs of the parts of the loop other than the plant
// (plant_benchmark.cpp has that): the protocol codec per frame, one
// controller update per controller kind, and the output writers per period.
//
//   build/default/bench/hilbench_loop_parts_benchmark
// Figures and the machine they ran on: docs/performance.md.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "report/signals_csv.hpp"
#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/e2e.hpp"
#include "hilbench/controller/cascade.hpp"
#include "hilbench/controller/failsafe.hpp"
#include "hilbench/controller_node/gains.hpp"

using namespace hilbench;

namespace {

std::string temp_dir() {
    char tmpl[] = "/tmp/hilbench-bm.XXXXXX";
    const char* d = ::mkdtemp(tmpl);
    return d ? d : "/tmp";
}

void BM_EncodeAttitude(benchmark::State& st) {
    can::Frame f;
    std::uint8_t c = 0;
    double roll = 0.1;
    for (auto _ : st) {
        roll = -roll;
        benchmark::DoNotOptimize(can::encode(can::Attitude{roll, -0.2, 3.0}, c, f));
        c = static_cast<std::uint8_t>((c + 1) & 15);
        benchmark::DoNotOptimize(f);
    }
}
BENCHMARK(BM_EncodeAttitude);

void BM_DecodeAttitude(benchmark::State& st) {
    can::Frame f;
    can::encode(can::Attitude{0.1, -0.2, 3.0}, 5, f);
    can::Attitude a;
    std::uint8_t c = 0;
    for (auto _ : st) {
        benchmark::DoNotOptimize(can::decode(f, a, c));
        benchmark::DoNotOptimize(a);
    }
}
BENCHMARK(BM_DecodeAttitude);

// The generic decode of a frame whose message the receiver does not know in
// advance (what the bench does for every frame it receives), plus the E2E check.
void BM_DecodeAnyPlusE2E(benchmark::State& st) {
    can::Frame f;
    can::encode_motors(can::Motors{{0.25, 0.5, 1.0}}, false, 9, f);
    can::Decoded d;
    can::E2EReceiver rx;
    std::int64_t t = 0;
    for (auto _ : st) {
        benchmark::DoNotOptimize(can::decode(f, d));
        rx.reset();
        benchmark::DoNotOptimize(rx.check(d.counter, t += 8'000'000));
    }
}
BENCHMARK(BM_DecodeAnyPlusE2E);

// One period of protocol work on both sides: 4 bench frames and 4
// controller frames encoded, and all 8 decoded.
void BM_CodecPeriod(benchmark::State& st) {
    can::Frame fr[8];
    can::Decoded d;
    std::uint32_t step = 0;
    for (auto _ : st) {
        const std::uint8_t c = can::counter_for_step(step);
        can::encode(can::Attitude{0.1, -0.2, 3.0}, c, fr[0]);
        can::encode(can::Rates{1.5, -0.25, 0.0}, c, fr[1]);
        can::encode(can::Setpoint{0.2, -0.1, 1.0}, c, fr[2]);
        can::encode(can::BenchSync{step, can::Mode::kRun, 0.5}, fr[3]);
        can::encode_motors(can::Motors{{0.25, 0.5, 1.0}}, false, c, fr[4]);
        can::encode_motors(can::Motors{{0.3, 0.4, 0.6}}, true, c, fr[5]);
        can::encode(can::Status{can::Mode::kRun, 0, step, 0}, c, fr[6]);
        can::encode(can::DobEstimate{{0.01, -0.02, 0.5}}, c, fr[7]);
        for (const auto& f : fr) benchmark::DoNotOptimize(can::decode(f, d));
        ++step;
    }
}
BENCHMARK(BM_CodecPeriod);

template <typename Controller>
void run_controller(benchmark::State& st, const Controller& proto) {
    Controller c = proto;
    controller::Measurement m;
    controller::Setpoint sp;
    sp.throttle = 0.55;
    int k = 0;
    for (auto _ : st) {
        // Inputs that move, so the sign() law and the mixer's limits switch.
        m.roll_rad = 0.05 * std::sin(0.01 * k);
        m.p_radps = 0.3 * std::cos(0.013 * k);
        sp.roll_rad = (k / 200) % 2 ? 0.1 : -0.1;
        benchmark::DoNotOptimize(c.update(m, sp));
        ++k;
    }
}

void BM_ControllerSmcDobPid(benchmark::State& st) {
    const auto g = node::load_gains(std::string(HILBENCH_SOURCE_DIR) + "/controller_under_test/gains/paper_smc_dob_pid.yaml");
    controller::SmcDobPidController c;
    c.configure(g.smc);
    run_controller(st, c);
}
BENCHMARK(BM_ControllerSmcDobPid);

void BM_ControllerCascadePid(benchmark::State& st) {
    const auto g = node::load_gains(std::string(HILBENCH_SOURCE_DIR) + "/controller_under_test/gains/baseline_cascade_pid.yaml");
    controller::CascadePidController c;
    c.configure(g.pid);
    run_controller(st, c);
}
BENCHMARK(BM_ControllerCascadePid);

// bus.log per period: 8 frames in candump -L format, then the flush the
// runner does every period (a write(2)).
void BM_CandumpWriterPeriod(benchmark::State& st) {
    const std::string dir = temp_dir();
    std::string err;
    auto w = can::CandumpWriter::create(dir + "/bus.log", true, err);
    can::LogEntry e;
    e.interface_name = "vcan0";
    can::encode(can::Attitude{0.1, -0.2, 3.0}, 5, e.frame);
    std::int64_t t = 1'700'000'000'000'000;
    for (auto _ : st) {
        for (int i = 0; i < 8; ++i) {
            e.timestamp_us = t += 100;
            w->write(e);
        }
        w->flush();
    }
    w.reset();
    std::remove((dir + "/bus.log").c_str());
    ::rmdir(dir.c_str());
}
BENCHMARK(BM_CandumpWriterPeriod);

// signals.csv per period: one row of 33 columns, flushed.
void BM_SignalsCsvRowPeriod(benchmark::State& st) {
    const std::string dir = temp_dir();
    {
        bench::SignalsCsv r(dir + "/signals.csv", 6);
        bench::Row row;
        for (int i = 0; i < 3; ++i) {
            row.euler_deg[i] = 1.234567 * (i + 1);
            row.rate_dps[i] = -12.3456 * (i + 1);
            row.dist_Nm[i] = 0.0123 * i;
            row.dhat_Nm[i] = 0.0119 * i;
        }
        for (int i = 0; i < 6; ++i) {
            row.motor[i] = 0.5 + 0.01 * i;
            row.rotor_radps[i] = 640.0 + i;
        }
        double t = 0;
        for (auto _ : st) {
            row.t_s = t += 0.008;
            r.write(row);
        }
    }
    std::remove((dir + "/signals.csv").c_str());
    ::rmdir(dir.c_str());
}
BENCHMARK(BM_SignalsCsvRowPeriod);

}  // namespace

BENCHMARK_MAIN();
