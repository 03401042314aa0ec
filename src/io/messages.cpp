// The loader's error messages: every reader names the file and the line or byte offset, and quotes
// the token it could not use, in one format.

#include "io/mesh_readers.hpp"

#include <bsnormal/error.hpp>

#include <cstdio>

namespace bsnormal::detail {

void failFile(const std::string& name, const std::string& what) { throw Error("bsnormal: " + name + ": " + what); }

void failLine(const std::string& name, std::size_t line, const std::string& what) {
    throw Error("bsnormal: " + name + ":" + std::to_string(line) + ": " + what);
}

void failByte(const std::string& name, std::size_t offset, const std::string& what) {
    throw Error("bsnormal: " + name + ": byte " + std::to_string(offset) + ": " + what);
}

std::string hexByte(unsigned char byte) {
    const char* digits = "0123456789abcdef";
    return {'0', 'x', digits[byte >> 4], digits[byte & 15]};
}

std::string formatNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

std::string quote(std::string_view token) {
    constexpr std::size_t kShown = 40;  // a message must stay short even for a 1 GB token
    std::string s = "'";
    for (std::size_t i = 0; i < std::min(token.size(), kShown); ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f)
            s += char(c);
        else
            s += "\\x" + hexByte(c).substr(2);
    }
    if (token.size() > kShown) s += "...";
    return s + "'";
}

}  // namespace bsnormal::detail
