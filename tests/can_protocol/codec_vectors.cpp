// Emits frames made by the C++ encoder from random in-range values, one JSON
// object per line: {"id":257,"data":[...],"values":{"ATT_Roll":0.1,...}}.
// The values are what was given to the encoder (not decoded back), so an
// independent decoder can check the encoder against the DBC.
// With a third argument "fd": CAN FD containers (container.hpp) instead,
// every slot filled from random values, the names as hilbench_fd.dbc has
// them (FD_ prefixed; plus the container's mask and CRC).
//   usage: can_codec_vectors FRAMES_PER_MESSAGE SEED [fd]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <cstring>
#include <string>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/container.hpp"

using namespace hilbench::can;

namespace {

// Random in-range values for one message; k = 0 and 1 give the range ends.
void random_values(const MessageDef& def, int k, std::mt19937_64& rng, double* v) {
    const std::size_t n = def.signal_count - 2u;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& s = def.signals[i + 2];
        std::uniform_real_distribution<double> u(s.min, s.max);
        v[i] = s.factor == 1.0 ? std::round(u(rng)) : u(rng);
        if (k == 0) v[i] = s.min;
        if (k == 1) v[i] = s.max;
    }
}

// One container of every page: each slot's PDU from random values, the
// values under their FD_ signal names, and the mask, CRC and (where the
// container has pages) page as the DBC names them.
bool fd_vector(std::uint32_t cid, std::size_t page, int k, std::mt19937_64& rng) {
    Frame pdus[kContainerSlots];
    std::size_t n = 0;
    std::string values;
    for (std::size_t slot = 0; slot < kContainerSlots && container_slot_id(cid, slot, page) != 0; ++slot, ++n) {
        const MessageDef* def = find_message(container_slot_id(cid, slot, page), false);
        if (def == nullptr) return false;
        double v[kMaxAppSignals];
        random_values(*def, k, rng, v);
        const auto counter = static_cast<std::uint8_t>((k + static_cast<int>(slot)) & 15);
        if (encode(*def, v, def->signal_count - 2u, counter, pdus[slot]) != CodecStatus::kOk) return false;
        char buf[128];
        std::snprintf(buf, sizeof buf, "%s\"FD_%s\":%u,\"FD_%s\":%u", values.empty() ? "" : ",", def->signals[0].name,
                      pdus[slot].data[0], def->signals[1].name, counter);
        values += buf;
        for (std::size_t i = 0; i + 2 < def->signal_count; ++i) {
            std::snprintf(buf, sizeof buf, ",\"FD_%s\":%.17g", def->signals[i + 2].name, v[i]);
            values += buf;
        }
    }
    Frame c;
    if (pack_container(cid, pdus, n, c) != CodecStatus::kOk) return false;
    const char* name = cid == kBenchContainerId ? "BENCH_FD_STEP" : "CTRL_FD_ANSWER";
    std::printf("{\"id\":%u,\"fd\":true,\"data\":[", c.id);
    for (std::size_t b = 0; b < c.len; ++b) std::printf("%s%u", b ? "," : "", c.data[b]);
    std::printf("],\"values\":{%s,\"FD_%s_Mask\":%u,\"FD_%s_CRC\":%u", values.c_str(), name, c.data[kContainerMaskByte],
                name, c.data[kContainerCrcByte]);
    if (container_pages(cid) > 1) std::printf(",\"FD_%s_Page\":%zu", name, page);
    std::printf("}}\n");
    return true;
}

int fd_vectors(int per_container, std::mt19937_64& rng) {
    for (const std::uint32_t cid : {kBenchContainerId, kControllerContainerId}) {
        for (std::size_t page = 0; page < container_pages(cid); ++page) {
            for (int k = 0; k < per_container; ++k) {
                if (!fd_vector(cid, page, k, rng)) return 1;
            }
        }
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const int per_message = argc > 1 ? std::atoi(argv[1]) : 500;
    const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
    std::mt19937_64 rng(seed);
    if (argc > 3 && std::strcmp(argv[3], "fd") == 0) return fd_vectors(per_message, rng);
    for (std::size_t m = 0; m < kMessageCount; ++m) {
        const MessageDef& def = messages()[m];
        const std::size_t n = def.signal_count - 2u;
        for (int k = 0; k < per_message; ++k) {
            double v[kMaxAppSignals];
            for (std::size_t i = 0; i < n; ++i) {
                const auto& s = def.signals[i + 2];
                std::uniform_real_distribution<double> u(s.min, s.max);
                v[i] = s.factor == 1.0 ? std::round(u(rng)) : u(rng);
                if (k == 0) v[i] = s.min;  // the range ends are the interesting cases
                if (k == 1) v[i] = s.max;
            }
            const auto counter = static_cast<std::uint8_t>(k & 15);
            Frame f;
            if (encode(def, v, n, counter, f) != CodecStatus::kOk) {
                std::fprintf(stderr, "encode failed for %s\n", def.name);
                return 1;
            }
            std::printf("{\"id\":%u,\"data\":[", f.id);
            for (int b = 0; b < 8; ++b) {
                std::printf("%s%u", b ? "," : "", f.data[static_cast<std::size_t>(b)]);
            }
            std::printf("],\"values\":{\"%s\":%u,\"%s\":%u", def.signals[0].name, f.data[0], def.signals[1].name,
                        counter);
            for (std::size_t i = 0; i < n; ++i) {
                std::printf(",\"%s\":%.17g", def.signals[i + 2].name, v[i]);
            }
            std::printf("}}\n");
        }
    }
    return 0;
}
