#include "build/7_face_records.hpp"

#include "build/pn_mid_edge.hpp"
#include "common/parallel.hpp"

#include <bsnormal/error.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>

namespace bsnormal::detail {

namespace {

// A face is left on the fast path only if its blend provably keeps at least this component
// along the face normal everywhere on it (and, for Cubic, 1e-6 outside it: kLargestUnliftedCorrection).
constexpr double kSafeMargin = 1e-3;
// Up to delta = 1e-6 outside the triangle, beyond edge k, the correction's weight lambda_k = w_{k+2}
// is below 0, so its term pulls against the bound's sign; with every stored component at most
// this, V . n <= sqrt(3) 128 = 222, its quadratic overshoots that by at most 5/4, and with the
// neighbouring edge's term next to a corner (half as much) the correction takes at most
// 1.5 (5/4) 222 delta = 4.2e-4; the cubic part's controls differ by at most about 109 (each edge
// offset is within kCubicLargestStep's 42.7, the centre within 64 of the corner mean), so it
// falls by at most 3 109 delta = 3.3e-4 beyond the edge: 7.5e-4 in all, inside the margin, which
// holds on the edge itself. A face with a larger value (beside a sliver, whose cross derivative
// grows like 1 / its height: none on data/, whose largest unflagged value is 62.5) takes the
// clamping path, which lifts whatever goes below.
constexpr double kLargestUnliftedCorrection = 128.0;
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

// The faces on the clamping path, found chunk by chunk (or block by block) in parallel and joined
// in chunk order: increasing, as FieldStorage::clampNormal's search needs, and the same for any
// thread count. One list per chunk (chunkCount) or block (blockCount).
class ClampedFaces {
public:
    explicit ClampedFaces(std::size_t lists) : lists_(lists) {}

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
    Buffer<Buffer<std::uint32_t>> lists_;
};

// A scalar cubic on the triangle in Bernstein form: c[i][j] multiplies 3!/(i! j! k!) a^i b^j c^k,
// k = 3 - i - j, for the barycentric weights (a, b, c) of corners 0, 1, 2.
using BernsteinCubic = std::array<std::array<double, 4>, 4>;

// The cubic's blossom at three barycentric points (three de Casteljau steps, one per point).
double blossom(BernsteinCubic c, const glm::dvec3 (&q)[3]) {
    for (int degree = 3, step = 0; degree > 0; --degree, ++step)
        for (int i = 0; i < degree; ++i)
            for (int j = 0; i + j < degree; ++j)
                c[i][j] = q[step].x * c[i + 1][j] + q[step].y * c[i][j + 1] + q[step].z * c[i][j];
    return c[0][0];
}

// The least on [lo, hi] (within [0, 1]) of the quadratic through (0, v[0]), (1/2, v[1]), (1, v[2]).
double lowestOn(const double (&v)[3], double lo, double hi) {
    const double b = 4.0 * v[1] - 3.0 * v[0] - v[2], c = 2.0 * (v[0] + v[2]) - 4.0 * v[1];  // v0 + b t + c t^2
    auto at = [&](double t) { return v[0] + t * (b + t * c); };
    double lowest = std::min(at(lo), at(hi));
    if (c > 0.0 && -b > 2.0 * c * lo && -b < 2.0 * c * hi) lowest = std::min(lowest, v[0] - b * b / (4.0 * c));  // vertex inside
    return lowest;
}

// Whether a Cubic face's blend keeps at least kSafeMargin along the face normal n on the whole
// triangle: `along`, its cubic part's component in Bernstein form, less the most the correction
// can take away. The correction is sum_k omega_k lambda_k V_k(t_k), V_k the quadratic through its
// stored values at t = 0, 1/2, 1, whose components along n are `correction[k]`; omega_k >= 0 sum
// to 1, and lambda_k = w_{k+2} (1 - f w_{k+2}), f in [0, 0.75] (cubicCorrectionFalloff), so
// 0 <= lambda_k <= w_{k+2}. On a part of the triangle where t_k stays in [lo, hi] (t_k =
// w_{k+1} / (w_k + w_{k+1}) is a ratio of linear functions: it is extreme at the part's corners),
// edge k takes away at most drop_k = max(0, -least of V_k . n on [lo, hi]) times omega_k lambda_k,
// which is at most w_{k+2}; sum_k omega_k lambda_k <= 1/3 bounds the sum by max drop / 3; and with
// (p, q, r) = (w_k, w_{k+1}, w_{k+2}), omega_k lambda_k <= p^2 q^2 r / (q^2 r^2 + r^2 p^2) <=
// p q / (2 r): on a part, with p and q at their largest and r at its least, where that is above
// 0 (else r at its largest), summed over k: small near the corners, where the other two bounds
// are not (docs/method.md, section 10, "Hemisphere"). Tested on the whole
// triangle first, then on 4, 16 and 64 equal parts, each part's Bernstein coefficients being
// blossoms at its corners (De Casteljau subdivision; Farin, "Curves and Surfaces for CAGD",
// triangular Bezier patches): by the convex hull property the lowest coefficient bounds the cubic
// there, tighter the smaller the part.
bool cubicStaysAbove(const BernsteinCubic& along, const double (&correction)[3][3]) {
    // The least the cubic part must keep where the weights lie within [least, largest] and t_k
    // within [tLow[k], tHigh[k]].
    auto floorOn = [&](const glm::dvec3& least, const glm::dvec3& largest, const double (&tLow)[3], const double (&tHigh)[3]) {
        double anyDrop = 0.0, byLambda = 0.0, byCorners = 0.0;
        for (int k = 0; k < 3; ++k) {
            const int l = (k + 1) % 3, m = (k + 2) % 3;
            const double drop = std::max(0.0, -lowestOn(correction[k], tLow[k], tHigh[k]));
            anyDrop = std::max(anyDrop, drop / 3.0);
            byLambda = std::max(byLambda, largest[m] * drop);
            byCorners += drop * (least[m] > 0.0 ? std::min(largest[m], largest[k] * largest[l] / (2.0 * least[m])) : largest[m]);
        }
        return kSafeMargin + std::min({anyDrop, byLambda, byCorners});
    };
    // The whole triangle first, where the blossoms at its corners are the coefficients themselves
    // (each de Casteljau step at a unit weight vector picks one coefficient, exactly): most faces
    // pass here, at a tenth of the blossoms' cost. Not finite: the blossoms decide, as before.
    const double wholeFloor = floorOn(glm::dvec3(0.0), glm::dvec3(1.0), {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});
    bool finiteCoefficients = true, wholeAbove = true;
    for (int i = 0; i <= 3; ++i)
        for (int j = 0; i + j <= 3; ++j) {
            finiteCoefficients = finiteCoefficients && std::isfinite(along[i][j]);
            wholeAbove = wholeAbove && !(along[i][j] < wholeFloor);
        }
    if (finiteCoefficients && wholeAbove) return true;
    // At a corner the blend is the corner's normal (the correction vanishes there): one below the
    // margin decides at once, before any part is tried.
    if (!(along[3][0] >= kSafeMargin && along[0][3] >= kSafeMargin && along[0][0] >= kSafeMargin)) return false;
    auto partStaysAbove = [&](const glm::dvec3 (&p)[3]) {
        // The weights are linear: on the part each lies between its least and largest at the corners.
        glm::dvec3 least = p[0], largest = p[0];
        for (const glm::dvec3& x : p) least = glm::min(least, x), largest = glm::max(largest, x);
        double tLow[3], tHigh[3];
        for (int k = 0; k < 3; ++k) {
            const int l = (k + 1) % 3;
            tLow[k] = 1.0, tHigh[k] = 0.0;
            for (const glm::dvec3& x : p) {
                const double sum = x[k] + x[l];
                const double t = sum > 0.0 ? x[l] / sum : -1.0;  // -1: the part holds corner k + 2, t_k takes every value
                if (t < 0.0) tLow[k] = 0.0, tHigh[k] = 1.0;
                else tLow[k] = std::min(tLow[k], t), tHigh[k] = std::max(tHigh[k], t);
            }
        }
        const double floor = floorOn(least, largest, tLow, tHigh);
        for (int i = 0; i <= 3; ++i)
            for (int j = 0; i + j <= 3; ++j) {
                glm::dvec3 q[3];
                int m = 0;
                for (int r = 0; r < i; ++r) q[m++] = p[0];
                for (int r = 0; r < j; ++r) q[m++] = p[1];
                while (m < 3) q[m++] = p[2];
                if (!(blossom(along, q) >= floor)) return false;  // NaN too
            }
        return true;
    };
    for (int parts = finiteCoefficients ? 2 : 1; parts <= 8; parts *= 2) {
        const double h = 1.0 / parts;
        auto at = [&](int i, int j) { return glm::dvec3(1.0 - (i + j) * h, i * h, j * h); };
        bool above = true;
        for (int i = 0; i < parts && above; ++i)
            for (int j = 0; i + j < parts && above; ++j) {
                above = partStaysAbove({at(i, j), at(i + 1, j), at(i, j + 1)});
                if (above && i + j + 1 < parts) above = partStaysAbove({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
            }
        if (above) return true;
    }
    return false;
}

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

void buildPhongRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry, unsigned threads,
                       std::span<const std::uint32_t> callerFace) {
    copyFanNormals(storage, fans, threads);
    storage.phong.resize(storage.faceCount);
    ClampedFaces clamped(chunkCount(threads, storage.faceCount));
    // Written at the caller's faces, the records are scattered (fetched ahead, as step 1b moves
    // them) instead of written in order and moved after: one pass and one array fewer.
    constexpr std::size_t kAhead = 16;
    forEachChunk(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        for (std::size_t f = begin; f < end; ++f) {
            PhongFace r;
            setIndices(r.normalIndex, fans, f);
            // A convex blend of the vertex normals stays above the face if each of them does.
            if (lowestVertexNormal(storage, r, geometry.normal[f]) < kSafeMargin) clamped.mark(chunk, r, f);
            if (callerFace.empty()) {
                storage.phong[f] = r;
            } else {
                if (f + kAhead < end) __builtin_prefetch(&storage.phong[callerFace[f + kAhead]], 1);
                storage.phong[callerFace[f]] = r;
            }
        }
    });
    clamped.store(storage, geometry);
}

void buildPNRecords(FieldStorage& storage, std::span<const glm::vec3> positions,
                    std::span<const glm::uvec3> triangles, const Fans& fans, const FaceGeometry& geometry,
                    unsigned threads) {
    storage.pn.resize(storage.faceCount);
    ClampedFaces clamped(chunkCount(threads, storage.faceCount));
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
            std::fill(std::begin(r.padding), std::end(r.padding), std::uint8_t(0));  // resize left it unwritten
            r.flags = 0;
            if (lowest < kSafeMargin) clamped.mark(chunk, r.flags, f);
        }
    });
    clamped.store(storage, geometry);
}

void buildBSplineRecords(FieldStorage& storage, const Fans& fans, const FaceGeometry& geometry,
                         std::span<const EdgeDetail> details, unsigned threads) {
    const double largestMid = largestComponent(threads, details.size(), [&](std::size_t c) { return details[c].mid; });
    const double largestSkew = largestComponent(threads, details.size(), [&](std::size_t c) { return details[c].skew; });
    storage.midScale = float(largestMid / double(kInt16Max));
    storage.skewScale = float(largestSkew / double(kInt8Max));

    storage.bspline.resize(storage.faceCount);
    ClampedFaces clamped(chunkCount(threads, storage.faceCount));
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
    // Over each edge's pair once: the same values as over every half-edge's.
    const double largestEdge =
        largestComponent(threads, controls.edgePairs.size(), [&](std::size_t i) { return controls.edgePairs[i]; });
    storage.edgeScale = float(largestEdge / double(kInt16Max));

    storage.cubic.resize(storage.faceCount);
    // Blocks taken in turn, not halves: a face's hemisphere test costs from one to 85 parts' worth,
    // so the halves of a mesh can differ by much.
    ClampedFaces clamped(blockCount(threads, storage.faceCount));
    forEachBlock(threads, storage.faceCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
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
            if (largestCorrection >= kCubicSmallestCorrection) {
                int e = 0;
                std::frexp(largestCorrection / double(kInt16Max), &e);  // largest / 32767 <= 2^e
                exponent = std::clamp(e + kCubicCorrectionBias, 1, kCubicCorrectionLargest);
            }
            r.flags = static_cast<std::uint8_t>(exponent << kCubicCorrectionShift);
            const float correctionScale = exponent ? r.correctionScale() : 0.0f;
            // The stored values, decoded, for the hemisphere test.
            double correctionAlong[3][3];  // per edge, its stored values along ng
            for (int k = 0; k < 3; ++k) {
                for (int side = 0; side < 2; ++side) {
                    const glm::dvec3& e = controls.edge(3 * f + std::size_t(k), side);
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
                    correctionAlong[k][s] = glm::dot(stored, ng);
                }
            }
            r.centre = static_cast<std::uint8_t>(roundHalfAway(std::clamp(controls.centre[f], 0.0, 1.0) * double(kUint8Max)));
            const glm::dvec3 centre = cubicCentreControl(n, edge, cubicCentreStep(double(r.centre) / double(kUint8Max)));
            // The cubic's component along the face normal, in Bernstein form (edge k's controls
            // are edge[2k] next to corner k and edge[2k + 1] next to corner k + 1).
            BernsteinCubic along{};
            along[3][0] = glm::dot(n[0], ng), along[0][3] = glm::dot(n[1], ng), along[0][0] = glm::dot(n[2], ng);
            along[2][1] = glm::dot(edge[0], ng), along[1][2] = glm::dot(edge[1], ng);
            along[0][2] = glm::dot(edge[2], ng), along[0][1] = glm::dot(edge[3], ng);
            along[1][0] = glm::dot(edge[4], ng), along[2][0] = glm::dot(edge[5], ng);
            along[1][1] = glm::dot(centre, ng);
            if (largestCorrection > kLargestUnliftedCorrection || !cubicStaysAbove(along, correctionAlong))
                clamped.mark(chunk, r.flags, f);
        }
    });
    clamped.store(storage, geometry);
}

}  // namespace bsnormal::detail
