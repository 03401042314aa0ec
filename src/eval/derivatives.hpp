#pragma once
// The derivatives of the normalized normal with respect to the barycentrics (u, v), beside the
// kernels (eval/kernels.cpp) without touching them: each method's blend again, carried with its
// two derivatives (forward mode: every quantity is a value and its d/du, d/dv), then the
// derivative of the finishing step of eval/blend.hpp (the lift where a flagged face's blend
// points below it, the normalization). The formulas: docs/method.md, section 11.

#include "eval/records.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>

namespace bsnormal::detail {

/// d/du and d/dv of the unit normal `normal` that the field's kernel returned for (face, uv),
/// holding the other barycentric fixed: tangential to `normal` (to rounding). Zero for Flat, at
/// points where the finishing step fell back to the face normal, and for a null storage.
/// Precondition: storage.faceCount > face. No allocation, no exception.
void normalDerivatives(const FieldStorage& storage, std::uint32_t face, glm::vec2 uv, const glm::vec3& normal,
                       glm::vec3& dndu, glm::vec3& dndv) noexcept;

}  // namespace bsnormal::detail
