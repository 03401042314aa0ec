#include "method.hpp"

#include "names.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace bsn_render {

namespace {

// bsnormal's methods as a picture's caption names them; a run spells them as the tools do
// (suite::lowerName: "flat", "phong", "bspline", "pn", "cubic").
struct MethodLabel {
    bsnormal::Method method;
    std::string_view label;
};
constexpr MethodLabel kMethodLabels[] = {{bsnormal::Method::Flat, "FLAT"},
                                         {bsnormal::Method::Phong, "PHONG"},
                                         {bsnormal::Method::BSpline, "B-SPLINE"},
                                         {bsnormal::Method::PN, "PN"},
                                         {bsnormal::Method::Cubic, "CUBIC"}};

std::string_view labelOf(bsnormal::Method method) {
    return std::find_if(std::begin(kMethodLabels), std::end(kMethodLabels),
                        [&](const MethodLabel& n) { return n.method == method; })
        ->label;
}

}  // namespace

std::string ShadingMethod::name() const {
    if (subdivisions > 0) return "subdiv:" + std::to_string(subdivisions);
    return bsnormal::suite::lowerName(normals);
}

std::string ShadingMethod::label() const {
    if (subdivisions > 0) return "SUBDIV X" + std::to_string(subdivisions) + " + PHONG";
    return std::string(labelOf(normals));
}

std::optional<int> parseWholeNumber(std::string_view text, int low, int high) {
    int value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || value < low || value > high) return std::nullopt;
    return value;
}

ShadingMethod parseMethod(std::string_view text) {
    for (const MethodLabel& n : kMethodLabels)
        if (text == bsnormal::suite::lowerName(n.method)) return {n.method, 0};
    constexpr std::string_view prefix = "subdiv:";
    if (text.starts_with(prefix)) {
        if (const std::optional<int> k = parseWholeNumber(text.substr(prefix.size()), 1, kMaxSubdivisions))
            return {bsnormal::Method::Phong, *k};
        throw std::invalid_argument("method '" + std::string(text) + "': K of subdiv:K must be a whole number in 1.." +
                                    std::to_string(kMaxSubdivisions));
    }
    throw std::invalid_argument("unknown method '" + std::string(text) +
                                "' (expected flat, phong, bspline, pn, cubic or subdiv:K)");
}

}  // namespace bsn_render
