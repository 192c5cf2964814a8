#pragma once
// The last few results of a typed configuration loader, each kept with the
// exact text it was parsed from. A file whose text is one of theirs gives
// that result without being parsed: yaml-cpp takes about 1.8 M instructions
// for a 1.3 kB vehicle file, a run loads its vehicle and gains twice (the
// scenario's check, then the run), and a sweep writes the same gains text
// into every run's folder (docs/performance.md). The file is still read, and
// checked, every time, so an edited file is parsed again. Only successes are
// kept: a parse that throws is run again, and its error names its own path.
// So T must not depend on the path (the path only reaches errors).
// Thread-safe.
#include <cstddef>
#include <deque>
#include <mutex>
#include <string>
#include <utility>

#include "hilbench/config/config_error.hpp"

namespace hilbench::config {

template <class T>
class FileMemo {
public:
    // parse(root, path) -> T on a miss; its errors, and read_config_file's,
    // pass through.
    template <class Parse>
    T load(const std::string& path, Parse&& parse) {
        std::string text = read_config_file(path);
        {
            const std::lock_guard<std::mutex> lock(mu_);
            for (const Entry& e : entries_) {
                if (e.text == text) {
                    ++hits_;
                    return e.value;
                }
            }
        }
        T value = parse(load_yaml_text(text, path), path);
        const std::lock_guard<std::mutex> lock(mu_);
        entries_.push_front(Entry{std::move(text), value});
        if (entries_.size() > kEntries) entries_.pop_back();
        return value;
    }
    // Loads answered from the memo so far (for tests).
    [[nodiscard]] long hits() const {
        const std::lock_guard<std::mutex> lock(mu_);
        return hits_;
    }

private:
    // A run's vehicle and gains, and a sweep's base files, with room to spare;
    // a pooled sweep worker meets a new gains file every run.
    static constexpr std::size_t kEntries = 4;
    struct Entry {
        std::string text;
        T value;
    };
    mutable std::mutex mu_;
    std::deque<Entry> entries_;
    long hits_ = 0;
};

}  // namespace hilbench::config
