#pragma once
// Step 7 (per hit): the evaluation kernels, one per method, and the choice among them.

#include <bsnormal/normal_field.hpp>

namespace bsnormal::detail {

enum class InstructionSet { Scalar, Sse2, Avx2 };

struct Kernels {
    using Kernel = glm::vec3 (*)(const NormalField&, std::uint32_t, glm::vec2) noexcept;

    /// The best instruction set this build and processor offer: AVX2 + FMA where the processor
    /// has them (checked once), else SSE2 (every x86-64), else plain C++.
    static InstructionSet best() noexcept;
    /// The kernel for `method` with `isa` (which must be available: at most best()).
    /// `built`: false for an empty field.
    static Kernel select(Method method, bool built, InstructionSet isa = best()) noexcept;
    static const char* name(InstructionSet isa) noexcept;

    /// evaluateNormals: the same kernels in a loop, with prefetching for scattered hits.
    static void evaluateMany(const NormalField& field, std::span<const Hit> hits, std::span<glm::vec3> normals,
                             InstructionSet isa = best()) noexcept;

    // Access to NormalField's hot members for the kernels (they are friends of NormalField).
    static const void* faces(const NormalField& f) noexcept { return f.faces_; }
    static const void* normals(const NormalField& f) noexcept { return f.normals_; }
    static float midScale(const NormalField& f) noexcept { return f.midScale_; }
    static float skewScale(const NormalField& f) noexcept { return f.skewScale_; }
    static std::uint32_t faceCount(const NormalField& f) noexcept { return f.faceCount_; }
    static const FieldStorage& storage(const NormalField& f) noexcept { return *f.storage_; }
    static Method method(const NormalField& f) noexcept { return f.method_; }
};

}  // namespace bsnormal::detail
