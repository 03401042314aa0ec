#pragma once
// A small file for a test, in the system's temporary folder, removed when the test is done.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace bsn_render::test {

class TempFile {
public:
    /// `name` keeps its extension (the loader picks the format by it); the process id makes it
    /// unique, as ctest runs test cases in parallel processes.
    TempFile(const std::string& name, std::string_view text)
        : path_(std::filesystem::temp_directory_path() / ("bsn-render-" + std::to_string(::getpid()) + "-" + name)) {
        std::ofstream(path_, std::ios::binary) << text;
    }
    ~TempFile() {
        std::error_code ignored;
        std::filesystem::remove(path_, ignored);
    }
    TempFile(const TempFile&) = delete;
    TempFile& operator=(const TempFile&) = delete;

    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace bsn_render::test
