#include "build/7_face_records.hpp"

#include "build/pn_mid_edge.hpp"

#include <bsnormal/error.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace bsnormal::detail {

// The correction's largest share along the face normal, as a multiple of its largest stored value:
// 5/4 (the quadratic's overshoot on [0, 1]) times 1/3 (the largest total weight of its edge terms).
constexpr double kCubicCorrectionReach = 1.25 / 3.0;
namespace {

// A face is left on the fast path only if its blend provably keeps at least this component
// along the face normal everywhere on it (and 1e-6 outside it).
constexpr double kSafeMargin = 1e-3;
// max of ls le |le - ls| over the triangle (at ls + le = 1, t = 1/2 +- 1/(2 sqrt 3)).
const double kSkewWeightBound = 1.0 / (6.0 * std::sqrt(3.0));

void copyFanNormals(FieldStorage& storage, const Fans& fans) {
    if (fans.count() > PhongFace::kIndexMask)
        throw Error("bsnormal: the mesh needs " + std::to_string(fans.count()) +
                    " vertex normals; at most 2147483647 are supported");
    storage.vertexNormals.reserve(fans.count());
    for (const glm::dvec3& n : fans.normal) storage.vertexNormals.emplace_back(glm::vec3(n), 0.0f);
}

void setIndices(std::uint32_t out[3], const Fans& fans, std::size_t face) {
    for (int k = 0; k < 3; ++k) out[k] = fans.fanOfCorner[3 * face + k];
}

// Marks the face for the clamping path: its flag, and its normal in the side table.
void addClampNormal(FieldStorage& storage, std::size_t face, const FaceGeometry& geometry) {
    storage.clampedFaces.push_back(static_cast<std::uint32_t>(face));
    storage.clampedNormals.emplace_back(geometry.normal[face]);
}
void markClamped(FieldStorage& storage, PhongFace& record, std::size_t face, const FaceGeometry& geometry) {
    record.normalIndex[0] |= PhongFace::kClampBit;
    addClampNormal(storage, face, geometry);
}
void markClamped(FieldStorage& storage, std::uint8_t& flags, std::size_t face, const FaceGeometry& geometry) {
    flags |= kClampFlag;
    addClampNormal(storage, face, geometry);
}

double lowestVertexNormal(const FieldStorage& storage, const PhongFace& record, const glm::dvec3& ng) {
    double lowest = 1.0;
    for (int k = 0; k < 3; ++k)
        lowest = std::min(lowest, glm::dot(glm::dvec3(glm::vec3(storage.vertexNormals[record.index(k)])), ng));
    return lowest;
}

}  // namespace

void buildFlatRecords(FieldStorage& storage, const FaceGeometry& geometry) {
    storage.faceNormals.reserve(geometry.normal.size());
    for (const glm::dvec3& n : geometry.normal) storage.faceNormals.emplace_back(n);
}

void buildPhongRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry) {
    copyFanNormals(storage, fans);
    storage.phong.resize(storage.faceCount);
    for (std::size_t f = 0; f < storage.faceCount; ++f) {
        PhongFace& r = storage.phong[f];
        setIndices(r.normalIndex, fans, f);
        // A convex blend of the vertex normals stays above the face if each of them does.
        if (lowestVertexNormal(storage, r, geometry.normal[f]) < kSafeMargin) markClamped(storage, r, f, geometry);
    }
}

void buildPNRecords(FieldStorage& storage, std::span<const glm::vec3> positions,
                    std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry) {
    storage.pn.resize(storage.faceCount);
    for (std::size_t f = 0; f < storage.faceCount; ++f) {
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
        if (lowest < kSafeMargin) markClamped(storage, r.flags, f, geometry);
    }
}

void buildBSplineRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                         std::span<const EdgeDetail> details) {
    double largestMid = 0.0, largestSkew = 0.0;
    for (const EdgeDetail& d : details)
        for (int i = 0; i < 3; ++i) {
            largestMid = std::max(largestMid, std::abs(double(d.mid[i])));
            largestSkew = std::max(largestSkew, std::abs(double(d.skew[i])));
        }
    storage.midScale = float(largestMid / double(kInt16Max));
    storage.skewScale = float(largestSkew / double(kInt8Max));

    storage.bspline.resize(storage.faceCount);
    for (std::size_t f = 0; f < storage.faceCount; ++f) {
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
        if (lowest - loss < kSafeMargin) markClamped(storage, r.flags, f, geometry);
    }
}

void buildCubicRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                       const CubicControls& controls) {
    double largestEdge = 0.0;
    for (const glm::dvec3& e : controls.edge)
        for (int i = 0; i < 3; ++i) largestEdge = std::max(largestEdge, std::abs(e[i]));
    storage.edgeScale = float(largestEdge / double(kInt16Max));

    storage.cubic.resize(storage.faceCount);
    for (std::size_t f = 0; f < storage.faceCount; ++f) {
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
        // The cubic is a convex combination of its controls on the triangle. The correction is
        // sum_k omega_k lambda_k V_k(t_k) with |V_k(t)| <= 5/4 of its largest value (the quadratic
        // through V(0), V(1/2), V(1)) and sum_k omega_k lambda_k <= 1/3 (docs/method.md, section 10,
        // "Hemisphere"), so it lowers the blend by at most 5/12 of its largest value.
        if (lowest - kCubicCorrectionReach * largestDrop < kSafeMargin) markClamped(storage, r.flags, f, geometry);
    }
}

}  // namespace bsnormal::detail
