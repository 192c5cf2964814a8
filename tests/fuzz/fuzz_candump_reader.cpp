// libFuzzer harness: the candump -L log reader, on arbitrary text. Each line
// goes through parse_candump_line, and the whole input through
// read_candump_log from a file. Invariants: no crash, hang or exception; a
// line that parses has an ID and length the format allows; a file that
// reads as fine yields no more entries than it has lines.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "hilbench/can_protocol/candump_log.hpp"

using namespace hilbench::can;

namespace {
std::string temp_path() {
    static const std::string p = "/tmp/hilbench-fuzz-candump-" + std::to_string(::getpid()) + ".log";
    return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::size_t lines = 0, start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        LogEntry e;
        std::string err;
        if (parse_candump_line(text.substr(start, end - start), e, err)) {
            const Frame& f = e.frame;
            if (f.len > (f.fd ? 64 : 8)) __builtin_trap();
            if (!e.error_frame && f.id > (f.extended ? 0x1FFFFFFFu : 0x7FFu)) __builtin_trap();
            // What was parsed formats back to a line that parses to the same entry.
            LogEntry again;
            std::string err2;
            if (!parse_candump_line(format_candump_line(e), again, err2)) __builtin_trap();
            if (!(again.frame == e.frame) || again.timestamp_us != e.timestamp_us ||
                again.interface_name != e.interface_name || again.error_frame != e.error_frame) {
                __builtin_trap();
            }
        } else if (err.empty()) {
            __builtin_trap();  // a refused line must say what was expected
        }
        ++lines;
        start = end + 1;
    }
    std::FILE* out = std::fopen(temp_path().c_str(), "wb");
    if (out == nullptr) return 0;
    std::fwrite(data, 1, size, out);
    std::fclose(out);
    const LogReadResult r = read_candump_log(temp_path());
    if (r.entries.size() > lines) __builtin_trap();
    return 0;
}
