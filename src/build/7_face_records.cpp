#include "build/7_face_records.hpp"

#include "build/pn_mid_edge.hpp"
#include "common/parallel.hpp"

#include <bsnormal/error.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace bsnormal::detail {
namespace {

// A face is left on the fast path only if its blend provably keeps at least this component
// along the face normal everywhere on it (and 1e-6 outside it).
constexpr double kSafeMargin = 1e-3;
// max of ls le |le - ls| over the triangle (at ls + le = 1, t = 1/2 +- 1/(2 sqrt 3)).
const double kSkewWeightBound = 1.0 / (6.0 * std::sqrt(3.0));

void copyFanNormals(FieldStorage& storage, const Fans& fans, unsigned threads) {
    if (fans.count() > PhongFace::kIndexMask)
        throw Error("bsnormal: the mesh needs " + std::to_string(fans.count()) +
                    " vertex normals; at most 2147483647 are supported");
    storage.vertexNormals.resize(fans.count());
    forEachChunk(threads, fans.count(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) storage.vertexNormals[i] = glm::vec4(glm::vec3(fans.normal[i]), 0.0f);
    });
}

void setIndices(std::uint32_t out[3], const Fans& fans, std::size_t face) {
    for (int k = 0; k < 3; ++k) out[k] = fans.fanOfCorner[3 * face + k];
}

// The faces on the clamping path, found chunk by chunk in parallel and joined in chunk order:
// increasing, as FieldStorage::clampNormal's search needs, and the same for any thread count.
class ClampedFaces {
public:
    ClampedFaces(unsigned threads, std::size_t faceCount) : lists_(chunkCount(threads, faceCount)) {}

    // Marks the face for the clamping path: its flag (Phong: the clamp bit), and its entry in the list.
    void mark(std::size_t chunk, PhongFace& record, std::size_t face) {
        record.normalIndex[0] |= PhongFace::kClampBit;
        lists_[chunk].push_back(static_cast<std::uint32_t>(face));
    }
    void mark(std::size_t chunk, std::uint8_t& flags, std::size_t face) {
        flags |= kClampFlag;
        lists_[chunk].push_back(static_cast<std::uint32_t>(face));
    }

    // The side table of the clamped faces' normals.
    void store(FieldStorage& storage, const FaceGeometry& geometry) const {
        std::size_t total = 0;
        for (const auto& list : lists_) total += list.size();
        storage.clampedFaces.reserve(total);
        storage.clampedNormals.reserve(total);
        for (const auto& list : lists_)
            for (const std::uint32_t face : list) {
                storage.clampedFaces.push_back(face);
                storage.clampedNormals.emplace_back(geometry.normal[face]);
            }
    }

private:
    std::vector<std::vector<std::uint32_t>> lists_;
};

double lowestVertexNormal(const FieldStorage& storage, const PhongFace& record, const glm::dvec3& ng) {
    double lowest = 1.0;
    for (int k = 0; k < 3; ++k)
        lowest = std::min(lowest, glm::dot(glm::dvec3(glm::vec3(storage.vertexNormals[record.index(k)])), ng));
    return lowest;
}

}  // namespace

void buildFlatRecords(FieldStorage& storage, const FaceGeometry& geometry, unsigned threads) {
    storage.faceNormals.resize(geometry.normal.size());
    forEachChunk(threads, geometry.normal.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) storage.faceNormals[f] = glm::vec3(geometry.normal[f]);
    });
}

void buildPhongRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry, unsigned threads) {
    copyFanNormals(storage, fans, threads);
    storage.phong.resize(storage.faceCount);
    ClampedFaces clamped(threads, storage.faceCount);
    forEachChunk(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t f = begin; f < end; ++f) {
            PhongFace& r = storage.phong[f];
            setIndices(r.normalIndex, fans, f);
            // A convex blend of the vertex normals stays above the face if each of them does.
            if (lowestVertexNormal(storage, r, geometry.normal[f]) < kSafeMargin) clamped.mark(chunk, r, f);
        }
    });
    clamped.store(storage, geometry);
}

void buildPNRecords(FieldStorage& storage, std::span<const glm::vec3> positions,
                    std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry,
                    unsigned threads) {
    storage.pn.resize(storage.faceCount);
    ClampedFaces clamped(threads, storage.faceCount);
    forEachChunk(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t f = begin; f < end; ++f) {
            PNFace& r = storage.pn[f];
            const glm::dvec3& ng = geometry.normal[f];
            double lowest = 1.0;
            for (int k = 0; k < 3; ++k) {
                const int l = (k + 1) % 3;
                const glm::dvec3& nk = fans.normal[fans.fanOfCorner[3 * f + k]];
                const glm::dvec3 mid = pnMidEdgeNormal(glm::dvec3(positions[triangles[f][k]]), nk,
                                                       glm::dvec3(positions[triangles[f][l]]),
                                                       fans.normal[fans.fanOfCorner[3 * f + l]]);
                glm::dvec3 stored;
                for (int i = 0; i < 3; ++i) {
                    r.normal[k][i] = float(nk[i]);
                    r.mid[k][i] = encodeSnorm16(mid[i]);
                    stored[i] = decodeSnorm16(r.mid[k][i]);
                }
                lowest = std::min({lowest, glm::dot(nk, ng), glm::dot(stored, ng)});
            }
            // All six Bernstein coefficients are non-negative on the triangle.
            r.flags = 0;
            if (lowest < kSafeMargin) clamped.mark(chunk, r.flags, f);
        }
    });
    clamped.store(storage, geometry);
}

void buildBSplineRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                         std::span<const EdgeDetail> details, unsigned threads) {
    // The largest values, chunk by chunk: a maximum does not depend on the order.
    std::vector<double> mids(chunkCount(threads, details.size()), 0.0), skews(mids.size(), 0.0);
    forEachChunk(threads, details.size(), [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t c = begin; c < end; ++c)
            for (int i = 0; i < 3; ++i) {
                mids[chunk] = std::max(mids[chunk], std::abs(double(details[c].mid[i])));
                skews[chunk] = std::max(skews[chunk], std::abs(double(details[c].skew[i])));
            }
    });
    const double largestMid = *std::max_element(mids.begin(), mids.end());
    const double largestSkew = *std::max_element(skews.begin(), skews.end());
    storage.midScale = float(largestMid / double(kInt16Max));
    storage.skewScale = float(largestSkew / double(kInt8Max));

    storage.bspline.resize(storage.faceCount);
    ClampedFaces clamped(threads, storage.faceCount);
    forEachChunk(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t f = begin; f < end; ++f) {
            BSplineFace& r = storage.bspline[f];
            const glm::dvec3& ng = geometry.normal[f];
            // Lower bound of the blend's component along the face normal: the vertex normals'
            // lowest, less the most each edge term can subtract (ls le <= 1/4).
            double lowest = 1.0, loss = 0.0;
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3& n = fans.normal[fans.fanOfCorner[3 * f + k]];
                const EdgeDetail& d = details[3 * f + k];
                glm::dvec3 mid, skew, stored;
                for (int i = 0; i < 3; ++i) {
                    r.normal[k][i] = float(n[i]);
                    stored[i] = double(r.normal[k][i]);
                    r.mid[k][i] = static_cast<std::int16_t>(encodeScaled(d.mid[i], storage.midScale, kInt16Max));
                    r.skew[k][i] = static_cast<std::int8_t>(encodeScaled(d.skew[i], storage.skewScale, kInt8Max));
                    mid[i] = double(r.mid[k][i]) * double(storage.midScale);
                    skew[i] = double(r.skew[k][i]) * double(storage.skewScale);
                }
                lowest = std::min(lowest, glm::dot(stored, ng));
                loss += std::abs(glm::dot(mid, ng)) / 4.0 + kSkewWeightBound * std::abs(glm::dot(skew, ng));
            }
            r.flags = 0;
            if (lowest - loss < kSafeMargin) clamped.mark(chunk, r.flags, f);
        }
    });
    clamped.store(storage, geometry);
}

void buildCubicRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                       const CubicControls& controls, unsigned threads) {
    std::vector<double> largest(chunkCount(threads, controls.edge.size()), 0.0);
    forEachChunk(threads, controls.edge.size(), [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t c = begin; c < end; ++c)
            for (int i = 0; i < 3; ++i) largest[chunk] = std::max(largest[chunk], std::abs(controls.edge[c][i]));
    });
    storage.edgeScale = float(*std::max_element(largest.begin(), largest.end()) / double(kInt16Max));

    storage.cubic.resize(storage.faceCount);
    ClampedFaces clamped(threads, storage.faceCount);
    forEachChunk(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t f = begin; f < end; ++f) {
            CubicFace& r = storage.cubic[f];
            const glm::dvec3& ng = geometry.normal[f];
            glm::dvec3 n[3], edge[6];
            for (int k = 0; k < 3; ++k) {
                n[k] = cubicCornerNormal(fans, 3 * f + std::size_t(k));
                for (int i = 0; i < 3; ++i) r.normal[k][i] = float(n[k][i]);
            }
            // The correction's scale: the least power of two that fits the face's largest value in int16.
            double largestCorrection = 0.0;
            for (std::size_t i = 0; i < 9; ++i)
                for (int j = 0; j < 3; ++j)
                    largestCorrection = std::max(largestCorrection, std::abs(controls.correction[9 * f + i][j]));
            int exponent = 0;  // 0: no correction
            if (largestCorrection > 0.0) {
                int e = 0;
                std::frexp(largestCorrection / double(kInt16Max), &e);  // largest / 32767 <= 2^e
                exponent = std::clamp(e + kCubicCorrectionBias, 1, kCubicCorrectionLargest);
            }
            r.flags = static_cast<std::uint8_t>(exponent << kCubicCorrectionShift);
            const float correctionScale = exponent ? r.correctionScale() : 0.0f;
            // The stored values, decoded, for the hemisphere test.
            double lowest = 1.0, largestDrop = 0.0;
            for (int k = 0; k < 3; ++k) {
                for (int side = 0; side < 2; ++side) {
                    const glm::dvec3& e = controls.edge[2 * (3 * f + std::size_t(k)) + std::size_t(side)];
                    glm::dvec3 stored;
                    for (int i = 0; i < 3; ++i) {
                        r.edge[k][side][i] = static_cast<std::int16_t>(encodeScaled(e[i], storage.edgeScale, kInt16Max));
                        stored[i] = double(r.edge[k][side][i]) * double(storage.edgeScale);
                    }
                    edge[2 * k + side] = n[side == 0 ? k : (k + 1) % 3] + stored;
                }
                for (int s = 0; s < 3; ++s) {
                    const glm::dvec3& v = controls.correction[3 * (3 * f + std::size_t(k)) + std::size_t(s)];
                    glm::dvec3 stored;
                    for (int i = 0; i < 3; ++i) {
                        r.correction[k][s][i] = static_cast<std::int16_t>(encodeScaled(v[i], correctionScale, kInt16Max));
                        stored[i] = double(r.correction[k][s][i]) * double(correctionScale);
                    }
                    largestDrop = std::max(largestDrop, std::abs(glm::dot(stored, ng)));
                }
            }
            r.centre = static_cast<std::uint8_t>(std::lround(std::clamp(controls.centre[f], 0.0, 1.0) * double(kUint8Max)));
            const glm::dvec3 centre = cubicCentreControl(n, edge, cubicCentreStep(double(r.centre) / double(kUint8Max)));
            lowest = std::min({glm::dot(n[0], ng), glm::dot(n[1], ng), glm::dot(n[2], ng), glm::dot(centre, ng)});
            for (const glm::dvec3& e : edge) lowest = std::min(lowest, glm::dot(e, ng));
            // The cubic is a convex combination of its controls on the triangle; the correction is a
            // convex combination of its three edges' terms, each at most w V(t) with w <= 1 and
            // |V(t)| <= 5/4 of its largest value (the quadratic through V(0), V(1/2), V(1)).
            if (lowest - 1.25 * largestDrop < kSafeMargin) clamped.mark(chunk, r.flags, f);
        }
    });
    clamped.store(storage, geometry);
}

}  // namespace bsnormal::detail
