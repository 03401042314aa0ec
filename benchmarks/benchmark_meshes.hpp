#pragma once
// Meshes, fields and hit lists shared by the benchmarks, built once per size and cached.

#include <bsnormal/bsnormal.hpp>

#include <glm/vec2.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bsnormal::bench {

/// The methods the benchmarks time. Their runs carry the enumerator's name, toString(method):
/// "BM_Evaluate/BSpline/...", "BM_Build/PN/..."; scripts/report.py finds the runs by these names,
/// never by the enum's values (whose order would then be a silent contract with the script).
inline constexpr Method kMethods[] = {Method::Flat, Method::Phong, Method::BSpline, Method::PN, Method::Cubic};

/// "prefix/Name" for a method's runs.
inline std::string runName(const char* prefix, Method method) {
    return std::string(prefix) + "/" + std::string(toString(method));
}

/// A torus with about `faces` triangles (an s x s/2 grid: R = 1, r = 0.35), cached.
const Mesh& torusWithFaces(std::size_t faces);

/// The field of torusWithFaces(faces) for `method`, built once: the evaluation benchmarks share it.
const NormalField& fieldFor(Method method, std::size_t faces);

/// `count` hits uniformly spread over the faces (random order), seeded.
std::vector<Hit> randomHits(std::size_t faceCount, std::size_t count);
/// The same hits sorted by face, as a screen-space sweep over a mesh meets them: consecutive hits
/// share faces and neighbouring records (compute-bound).
std::vector<Hit> coherentHits(std::size_t faceCount, std::size_t count);

}  // namespace bsnormal::bench
