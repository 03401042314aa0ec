#pragma once
// How a run computes shading normals: one of bsnormal's methods, or the seed paper's subdivision
// baseline (Loop subdivision K times, then Phong through bsnormal).

#include <bsnormal/normal_field.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace bsn_render {

struct ShadingMethod {
    bsnormal::Method normals = bsnormal::Method::BSpline;
    int subdivisions = 0;  ///< Loop subdivision rounds before the field is built; 0: none

    /// The spelling parseMethod accepts: "flat", "phong", "bspline", "pn", "cubic", "subdiv:2".
    std::string name() const;
    /// Upper-case caption for labelled pictures: "B-SPLINE", "SUBDIV X2 + PHONG".
    std::string label() const;
    bool operator==(const ShadingMethod&) const = default;
};

/// Largest K of "subdiv:K": each round multiplies the triangle count by 4.
inline constexpr int kMaxSubdivisions = 5;

/// The whole of `text` as a decimal integer in [low, high]; nothing if it is not one.
std::optional<int> parseWholeNumber(std::string_view text, int low, int high);

/// Parses "flat|phong|bspline|pn|cubic|subdiv:K" (K in 1..kMaxSubdivisions). Throws
/// std::invalid_argument with a message that lists the accepted spellings.
ShadingMethod parseMethod(std::string_view text);

}  // namespace bsn_render
