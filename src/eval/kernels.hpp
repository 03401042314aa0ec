#pragma once
// The per-hit evaluation: one kernel per method and instruction set, chosen once per field, and
// the batch form behind NormalField::evaluateNormals.

#include "eval/records.hpp"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <span>

namespace bsnormal::detail {

enum class InstructionSet { Scalar, Sse2, Avx2 };

/// One hit's normal. `records`: storage->records(); `storage`: null for an empty field (whose
/// kernel returns +Z). The same type as NormalField's private Kernel.
using Kernel = glm::vec3 (*)(const void* records, const FieldStorage* storage, std::uint32_t face,
                             glm::vec2 barycentric) noexcept;

/// The best instruction set this build and processor offer: AVX2 + FMA where the processor has
/// them (checked once), else SSE2 (every x86-64), else plain C++.
InstructionSet bestInstructionSet() noexcept;
const char* toString(InstructionSet isa) noexcept;

/// The kernel for `storage`'s method with `isa` (which must be available: at most
/// bestInstructionSet()). Null `storage`: the empty field's kernel.
Kernel selectKernel(const FieldStorage* storage, InstructionSet isa = bestInstructionSet()) noexcept;

/// normals[i] = the kernel's normal for hits[i], bit for bit, with prefetching for scattered
/// hits and, for BSpline with AVX2, two hits per instruction.
void evaluateMany(const FieldStorage& storage, std::span<const Hit> hits, std::span<glm::vec3> normals,
                  InstructionSet isa = bestInstructionSet()) noexcept;

}  // namespace bsnormal::detail
