#pragma once
// The derivatives of the normalized normal with respect to the barycentrics (u, v), beside the
// kernels (eval/kernels.cpp) without touching them: each method's blend again, carried with its
// two derivatives (forward mode: every quantity is a value and its d/du, d/dv), then the
// derivative of the finishing step of eval/blend.hpp (the lift where a flagged face's blend
// points below it, the normalization). The formulas: docs/method.md, section 11.

#include "eval/records.hpp"

#include <bsnormal/normal_field.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>

namespace bsnormal::detail {

/// `normal`, the unit normal that the field's kernel returned for (face, uv), with its d/du and d/dv
/// holding the other barycentric fixed: tangential to `normal` (to rounding). Zero for Flat and at
/// points where the finishing step fell back to the face normal. Precondition: storage.faceCount >
/// face. No allocation, no exception.
NormalDerivatives normalDerivatives(const FieldStorage& storage, std::uint32_t face, glm::vec2 uv,
                                    glm::vec3 normal) noexcept;

}  // namespace bsnormal::detail
