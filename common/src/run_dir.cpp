#include "hilbench/common/run_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace hilbench::run_dir {

std::string default_name(const std::string& name) {
    char stamp[32];
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&now, &tm);
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    return "out/" + name + "-" + stamp;
}

bool holds_run(const std::string& dir, const char* const* markers) {
    for (const char* const* m = markers; *m != nullptr; ++m) {
        if (::access((dir + "/" + *m).c_str(), F_OK) == 0) return true;
    }
    return false;
}

bool create(const std::string& dir, std::string& error, const char* sub) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0 && !S_ISDIR(st.st_mode)) {
        error = dir + " exists and is not a directory";
        return false;
    }
    const std::string full = sub != nullptr ? dir + "/" + sub : dir;
    for (std::size_t i = 1; i <= full.size(); ++i) {
        if (i == full.size() || full[i] == '/') {
            const std::string part = full.substr(0, i);
            if (::mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) {
                error = "cannot create " + part + ": " + std::strerror(errno);
                return false;
            }
        }
    }
    return true;
}

}  // namespace hilbench::run_dir
