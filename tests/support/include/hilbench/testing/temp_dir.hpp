#pragma once
// A scratch folder for one test under /tmp, removed with everything in it
// when the test ends, and reading a file back whole.
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hilbench::testing {

struct TempDir {
    std::string path;  // empty when mkdtemp failed (every file in it then fails to open)
    explicit TempDir(const std::string& tag = "hil-test") {
        std::string t = "/tmp/" + tag + ".XXXXXX";
        if (::mkdtemp(t.data()) != nullptr) path = t;
    }
    ~TempDir() {
        std::error_code ec;
        if (!path.empty()) std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    // Writes text into name (relative to the folder) and returns its path.
    std::string file(const std::string& name, const std::string& text) const {
        const std::string p = path + "/" + name;
        std::ofstream(p) << text;
        return p;
    }
};

// A file's whole content ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace hilbench::testing
