#pragma once
// Index conventions of every step of the library: the "no index" value, corners and half-edges.
//
// Corner c = 3 f + k is vertex k of face f; half-edge c runs from that corner's vertex to the next
// one (k + 1 mod 3) of the same face.

#include <glm/vec3.hpp>

#include <cstdint>
#include <span>

namespace bsnormal::detail {

/// "No such element": no edge, fan, vertex or normal. Larger than any valid index (a mesh has
/// fewer than 2^32 - 1 triangles, checked by validate).
inline constexpr std::uint32_t kNone = 0xffffffffu;

inline std::uint32_t nextCorner(std::uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
inline std::uint32_t prevCorner(std::uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }

/// The vertex at corner c.
inline std::uint32_t vertexAt(std::span<const glm::uvec3> triangles, std::uint32_t corner) {
    return triangles[corner / 3][corner % 3];
}

}  // namespace bsnormal::detail
