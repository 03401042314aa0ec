#include "method.hpp"

#include <charconv>
#include <stdexcept>

namespace bsn_render {

std::string ShadingMethod::name() const {
    if (subdivisions > 0) return "subdiv:" + std::to_string(subdivisions);
    switch (normals) {
    case bsnormal::Method::Flat: return "flat";
    case bsnormal::Method::Phong: return "phong";
    case bsnormal::Method::BSpline: return "bspline";
    case bsnormal::Method::PN: return "pn";
    }
    return "?";
}

std::string ShadingMethod::label() const {
    if (subdivisions > 0) return "SUBDIV X" + std::to_string(subdivisions) + " + PHONG";
    switch (normals) {
    case bsnormal::Method::Flat: return "FLAT";
    case bsnormal::Method::Phong: return "PHONG";
    case bsnormal::Method::BSpline: return "B-SPLINE";
    case bsnormal::Method::PN: return "PN";
    }
    return "?";
}

ShadingMethod parseMethod(std::string_view text) {
    if (text == "flat") return {bsnormal::Method::Flat, 0};
    if (text == "phong") return {bsnormal::Method::Phong, 0};
    if (text == "bspline") return {bsnormal::Method::BSpline, 0};
    if (text == "pn") return {bsnormal::Method::PN, 0};
    constexpr std::string_view prefix = "subdiv:";
    if (text.starts_with(prefix)) {
        const std::string_view digits = text.substr(prefix.size());
        int k = 0;
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), k);
        if (error == std::errc() && end == digits.data() + digits.size() && k >= 1 && k <= kMaxSubdivisions)
            return {bsnormal::Method::Phong, k};
        throw std::invalid_argument("method '" + std::string(text) + "': K of subdiv:K must be a whole number in 1.." +
                                    std::to_string(kMaxSubdivisions));
    }
    throw std::invalid_argument("unknown method '" + std::string(text) +
                                "' (expected flat, phong, bspline, pn or subdiv:K)");
}

}  // namespace bsn_render
