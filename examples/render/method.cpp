#include "method.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace bsn_render {

namespace {

// bsnormal's methods as a run spells them and as a picture's caption names them.
struct MethodName {
    bsnormal::Method method;
    std::string_view name, label;
};
constexpr MethodName kMethodNames[] = {{bsnormal::Method::Flat, "flat", "FLAT"},
                                       {bsnormal::Method::Phong, "phong", "PHONG"},
                                       {bsnormal::Method::BSpline, "bspline", "B-SPLINE"},
                                       {bsnormal::Method::PN, "pn", "PN"}};

const MethodName& namesOf(bsnormal::Method method) {
    return *std::find_if(std::begin(kMethodNames), std::end(kMethodNames),
                         [&](const MethodName& n) { return n.method == method; });
}

}  // namespace

std::string ShadingMethod::name() const {
    if (subdivisions > 0) return "subdiv:" + std::to_string(subdivisions);
    return std::string(namesOf(normals).name);
}

std::string ShadingMethod::label() const {
    if (subdivisions > 0) return "SUBDIV X" + std::to_string(subdivisions) + " + PHONG";
    return std::string(namesOf(normals).label);
}

std::optional<int> parseWholeNumber(std::string_view text, int low, int high) {
    int value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || value < low || value > high) return std::nullopt;
    return value;
}

ShadingMethod parseMethod(std::string_view text) {
    for (const MethodName& n : kMethodNames)
        if (text == n.name) return {n.method, 0};
    constexpr std::string_view prefix = "subdiv:";
    if (text.starts_with(prefix)) {
        if (const std::optional<int> k = parseWholeNumber(text.substr(prefix.size()), 1, kMaxSubdivisions))
            return {bsnormal::Method::Phong, *k};
        throw std::invalid_argument("method '" + std::string(text) + "': K of subdiv:K must be a whole number in 1.." +
                                    std::to_string(kMaxSubdivisions));
    }
    throw std::invalid_argument("unknown method '" + std::string(text) +
                                "' (expected flat, phong, bspline, pn or subdiv:K)");
}

}  // namespace bsn_render
