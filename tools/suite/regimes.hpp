#pragma once
// The analytic suite's vertex-normal regimes (docs/evaluation.md, section 2.7): the surface's exact
// normals supplied, or normals computed with each weighting. One list for the report and the tests.

#include <bsnormal/options.hpp>

namespace bsnormal::suite {

struct Regime {
    const char* name;
    bool supplied;  ///< the surface's exact normals are given to build; else they are computed
    VertexWeighting weighting;
};

inline constexpr Regime kRegimes[] = {{"exact", true, VertexWeighting::Angle},
                                      {"uniform", false, VertexWeighting::Uniform},
                                      {"area", false, VertexWeighting::Area},
                                      {"angle", false, VertexWeighting::Angle}};

}  // namespace bsnormal::suite
