#include "peak_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace bsn_render {

double peakMemoryMiB() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (!line.starts_with("VmHWM:")) continue;
        std::istringstream fields(line.substr(6));
        double kib = 0.0;
        std::string unit;
        if (fields >> kib >> unit && unit == "kB") return kib / 1024.0;
    }
    return -1.0;
}

}  // namespace bsn_render
