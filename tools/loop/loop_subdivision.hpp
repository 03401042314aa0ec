#pragma once
// The seed paper's "subdivision" baseline: Loop subdivision (OpenMesh's LoopT) of the coarse
// mesh, shaded afterwards with Phong. A tool-side comparison, not part of the library.

#include <bsnormal/mesh.hpp>

#include <cstddef>

namespace bsnormal::suite {

struct Subdivided {
    Mesh mesh;                     ///< positions and triangles only
    std::size_t droppedFaces = 0;  ///< input faces OpenMesh could not take (non-manifold)
};

/// `iterations` rounds of Loop subdivision; each multiplies the face count by 4.
Subdivided loopSubdivide(const Mesh& coarse, int iterations);

}  // namespace bsnormal::suite
