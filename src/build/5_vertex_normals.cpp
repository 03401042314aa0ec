#include "build/5_vertex_normals.hpp"

#include "common/parallel.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace bsnormal::detail {
namespace {

double cornerAngle(std::span<const glm::vec3> positions, const glm::uvec3& tri, int k) {
    const glm::dvec3 p(positions[tri[k]]);
    const glm::dvec3 a = glm::dvec3(positions[tri[(k + 1) % 3]]) - p;
    const glm::dvec3 b = glm::dvec3(positions[tri[(k + 2) % 3]]) - p;
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

// What one corner adds to its fan's normal.
struct CornerWeights {
    std::span<const glm::vec3> positions;
    std::span<const glm::uvec3> triangles;
    const FaceGeometry& geometry;
    VertexWeighting weighting;

    double operator()(std::uint32_t c) const {
        const std::uint32_t f = c / 3;
        if (weighting == VertexWeighting::Area) return geometry.area[f];
        if (weighting == VertexWeighting::Angle) return cornerAngle(positions, triangles[f], int(c % 3));
        return 1.0;
    }
};

// Whether a weighted sum of unit normals cancels (docs/method.md, section 2).
bool cancels(const glm::dvec3& sum, double weightSum) {
    return !(glm::length(sum) > 1e-6 * weightSum) || weightSum == 0.0;
}

// Whether a unit normal is above a face by the margin the fold rule asks.
bool aboveFace(const glm::dvec3& normal, const glm::dvec3& faceNormal) {
    return glm::dot(normal, faceNormal) >= kFoldMargin;
}

// The rules below only ever split fans, and a fan split in two or more adds fans: with the count
// unchanged, no fan was split and the corner groups still hold; otherwise they are freed.
void dropStaleCornerGroups(Fans& fans) {
    if (!fans.hasCornerGroups()) fans.byFan.reset();
}

// A new fan of `vertex` with the given normal; returns its number.
std::uint32_t addFan(Fans& fans, std::uint32_t vertex, const glm::dvec3& normal) {
    fans.vertexOfFan.push_back(vertex);
    fans.normal.push_back(normal);
    return static_cast<std::uint32_t>(fans.vertexOfFan.size() - 1);
}

// The fold rule on one fan whose normal is below one of its faces (docs/method.md, section 2,
// "Folds"). `corners`: the fan's corners in increasing order. Repeatedly: the corners still in
// play fall into components (joined by smooth edges between two of them); each component gets
// the weighted normal of its corners, and in each component whose normal is less than
// kFoldMargin above one of its faces the corner of the lowest face (the first on a tie) leaves
// and becomes a fan of its own with its face's normal. When no component has such a corner, each
// gets a fan (a cancelled one, a fan per corner, as in computeVertexNormals). The first fan made
// takes the fan's number, the others new ones, in the order they are made: all of it depends on
// the corner numbers only.
class FoldSplitter {
public:
    FoldSplitter(Fans& fans, std::span<const glm::uvec3> triangles, const FaceGeometry& geometry,
                 const EdgeTopology& topology, double creaseAngleRadians, const CornerWeights& weights)
        : fans_(fans), triangles_(triangles), geometry_(geometry), topology_(topology),
          crease_(creaseAngleRadians), weights_(weights) {}

    void split(std::uint32_t fan, std::span<const std::uint32_t> corners) {
        const std::size_t n = corners.size();
        active_.assign(n, true);
        parent_.resize(n);
        sum_.resize(n);
        weightSum_.resize(n);
        worst_.resize(n);
        lowest_.resize(n);
        const std::uint32_t vertex = fans_.vertexOfFan[fan];
        bool first = true;  // whether the fan's own number is still to be given
        for (bool detached = true; detached;) {
            components(corners);
            std::fill(sum_.begin(), sum_.end(), glm::dvec3(0.0));
            std::fill(weightSum_.begin(), weightSum_.end(), 0.0);
            for (std::size_t i = 0; i < n; ++i) {
                if (!active_[i] || geometry_.degenerate(corners[i] / 3)) continue;
                const double w = weights_(corners[i]);
                sum_[parent_[i]] += w * geometry_.normal[corners[i] / 3];
                weightSum_[parent_[i]] += w;
            }
            // The lowest face of each component whose normal is below it.
            std::fill(worst_.begin(), worst_.end(), kNoCorner);
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t root = parent_[i];
                if (!active_[i] || geometry_.degenerate(corners[i] / 3) || cancels(sum_[root], weightSum_[root]))
                    continue;
                const glm::dvec3 normal = sum_[root] / glm::length(sum_[root]);
                const double d = glm::dot(normal, geometry_.normal[corners[i] / 3]);
                if (d >= kFoldMargin) continue;
                if (worst_[root] == kNoCorner || d < lowest_[root]) {
                    worst_[root] = i;
                    lowest_[root] = d;
                }
            }
            detached = false;
            for (std::size_t root = 0; root < n; ++root) {
                if (worst_[root] == kNoCorner) continue;
                const std::size_t i = worst_[root];
                active_[i] = false;
                fans_.fanOfCorner[corners[i]] = addFanOrReuse(fan, first, vertex, geometry_.normal[corners[i] / 3]);
                detached = true;
            }
        }
        // The final components: a cancelled one splits into flat corners, as in the first pass.
        for (std::size_t root = 0; root < n; ++root) {
            if (!active_[root] || parent_[root] != root) continue;
            if (cancels(sum_[root], weightSum_[root])) {
                for (std::size_t i = root; i < n; ++i)
                    if (active_[i] && parent_[i] == root)
                        fans_.fanOfCorner[corners[i]] =
                            addFanOrReuse(fan, first, vertex, geometry_.normal[corners[i] / 3]);
                continue;
            }
            const std::uint32_t to = addFanOrReuse(fan, first, vertex, sum_[root] / glm::length(sum_[root]));
            for (std::size_t i = root; i < n; ++i)
                if (active_[i] && parent_[i] == root) fans_.fanOfCorner[corners[i]] = to;
        }
    }

private:
    static constexpr std::size_t kNoCorner = ~std::size_t(0);

    // The first call takes the fan's own number (and sets its normal), later ones new fans.
    std::uint32_t addFanOrReuse(std::uint32_t fan, bool& first, std::uint32_t vertex, const glm::dvec3& normal) {
        if (first) {
            first = false;
            fans_.normal[fan] = normal;
            return fan;
        }
        return addFan(fans_, vertex, normal);
    }

    std::size_t find(std::size_t i) {
        while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
        return i;
    }

    // Union-find over the active corners across the smooth edges between two of them; afterwards
    // parent_[i] is the smallest index of i's component.
    void components(std::span<const std::uint32_t> corners) {
        const std::size_t n = corners.size();
        std::iota(parent_.begin(), parent_.end(), std::size_t(0));
        for (std::size_t i = 0; i < n; ++i) {
            if (!active_[i]) continue;
            const std::uint32_t c = corners[i];
            // Half-edge c leaves the vertex, prevCorner(c) arrives at it; across each, the
            // neighbour's corner at the vertex (as findFans joins them).
            for (const std::uint32_t h : {c, prevCorner(c)}) {
                const std::uint32_t e = topology_.edgeOfHalfEdge[h];
                if (e == kNone || !isSmoothEdge(topology_, e, triangles_, geometry_, crease_)) continue;
                const auto halfEdges = topology_.halfEdgesOf(e);
                const std::uint32_t other = halfEdges[0] == h ? halfEdges[1] : halfEdges[0];
                const std::uint32_t neighbour = h == c ? nextCorner(other) : other;
                const auto at = std::lower_bound(corners.begin(), corners.end(), neighbour);
                if (at == corners.end() || *at != neighbour) continue;
                const std::size_t j = std::size_t(at - corners.begin());
                if (!active_[j]) continue;
                const std::size_t a = find(i), b = find(j);
                if (a < b) parent_[b] = a;
                else if (b < a) parent_[a] = b;
            }
        }
        for (std::size_t i = 0; i < n; ++i) parent_[i] = find(i);
    }

    Fans& fans_;
    std::span<const glm::uvec3> triangles_;
    const FaceGeometry& geometry_;
    const EdgeTopology& topology_;
    double crease_;
    const CornerWeights& weights_;
    // Scratch, sized to the largest fan split so far.
    Buffer<bool> active_;
    Buffer<std::size_t> parent_, worst_;
    Buffer<glm::dvec3> sum_;
    Buffer<double> weightSum_, lowest_;
};

// Each fan's weighted sum of its corners' face normals, in increasing corner order, from one
// pass over the corners cut into chunks: a chunk sums the fans that no earlier chunk has a
// corner of (its own: their first corners are in it) and defers its corners of the others, added
// after, chunk by chunk in corner order, so that every fan's additions come in the order of one
// loop over the corners (the same sums, bit for bit, for any thread count). Fans are numbered by
// first corner, so on a coherent mesh a chunk defers only the few fans across its start. Sets
// fans.normal (unit, or a cancelled fan's to be set) and cancelled.
void sumByCorners(Fans& fans, const FaceGeometry& geometry, const CornerWeights& weights,
                  Buffer<std::uint8_t>& cancelled, unsigned threads) {
    const std::size_t cornerCount = fans.fanOfCorner.size(), fanCount = fans.count();
    Buffer<double> weightSum;
    parallelFill(threads, weightSum, fanCount, 0.0);
    parallelFill(threads, fans.normal, fanCount, glm::dvec3(0.0));
    const std::size_t chunks = chunkCount(threads, cornerCount);
    // The largest fan number in each chunk, then before it: a chunk's own fans are those above.
    Buffer<std::uint32_t> largest(chunks, 0);
    if (chunks > 1)
        forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
            std::uint32_t most = 0;
            for (std::size_t c = begin; c < end; ++c) most = std::max(most, fans.fanOfCorner[c]);
            largest[chunk] = most;
        });
    Buffer<std::uint32_t> own(chunks, 0);  // fans numbered below own[k] may have a corner before chunk k
    for (std::size_t b = 1; b < chunks; ++b) own[b] = std::max(own[b - 1], largest[b - 1] + 1);
    struct Deferred {
        std::uint32_t corner;
        double weight;
    };
    std::vector<Buffer<Deferred>> deferred(chunks);
    forEachChunk(threads, cornerCount, [&](std::size_t begin, std::size_t end, std::size_t chunk) {
        Buffer<Deferred> later;  // a local: the chunks' vector headers share a cache line
        for (auto c = std::uint32_t(begin); c < end; ++c) {
            if (geometry.degenerate(c / 3)) continue;
            const std::uint32_t fan = fans.fanOfCorner[c];
            const double w = weights(c);
            if (fan < own[chunk]) {
                later.push_back({c, w});
                continue;
            }
            fans.normal[fan] += w * geometry.normal[c / 3];
            weightSum[fan] += w;
        }
        deferred[chunk].swap(later);
    });
    for (std::size_t chunk = 1; chunk < chunks; ++chunk)
        for (const Deferred& d : deferred[chunk]) {
            const std::uint32_t fan = fans.fanOfCorner[d.corner];
            fans.normal[fan] += d.weight * geometry.normal[d.corner / 3];
            weightSum[fan] += d.weight;
        }
    forEachChunk(threads, fanCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t fan = begin; fan < end; ++fan) {
            glm::dvec3& sum = fans.normal[fan];
            cancelled[fan] = cancels(sum, weightSum[fan]);
            if (!cancelled[fan]) sum = sum / glm::length(sum);  // a cancelled fan's is set below
        }
    });
}

}  // namespace

void computeVertexNormals(Fans& fans, std::span<const glm::vec3> positions,
                          std::span<const glm::uvec3> triangles, const FaceGeometry& geometry,
                          VertexWeighting weighting, std::span<const glm::vec3> supplied,
                          const EdgeTopology* topology, double creaseAngleRadians, unsigned threads,
                          bool keepCornerGroups) {
    if (!supplied.empty()) {
        const std::size_t fanCount = fans.count();
        fans.normal.resize(fanCount);
        forEachChunk(threads, fanCount, [&](std::size_t begin, std::size_t end, std::size_t) {
            for (std::size_t fan = begin; fan < end; ++fan)
                fans.normal[fan] = glm::normalize(glm::dvec3(supplied[fans.vertexOfFan[fan]]));
        });
        // A corner whose supplied normal is not above its face takes the face's normal, as a fan
        // of its own (docs/method.md, section 2, "Folds"); rare, so found in parallel and moved on one thread.
        const auto folded = [&](std::uint32_t c) {
            const std::uint32_t f = c / 3;
            return !geometry.degenerate(f) && !aboveFace(fans.normal[fans.fanOfCorner[c]], geometry.normal[f]);
        };
        const std::size_t cornerCount = fans.fanOfCorner.size();
        for (std::size_t c = findFirst(threads, cornerCount, [&](std::size_t i) { return folded(std::uint32_t(i)); });
             c < cornerCount; ++c) {
            if (!folded(std::uint32_t(c))) continue;
            fans.fanOfCorner[c] = addFan(fans, fans.vertexOfFan[fans.fanOfCorner[c]], geometry.normal[c / 3]);
        }
        dropStaleCornerGroups(fans);
        return;
    }

    // Each fan sums its corners' weighted face normals in increasing corner order, as one loop
    // over the corners would, but fan by fan in parallel (corners grouped by fan first): the same
    // sums, bit for bit, for any thread count.
    const CornerWeights weights{positions, triangles, geometry, weighting};
    fans.normal.resize(fans.count());
    Buffer<std::uint8_t> cancelled(fans.count());
    if (!keepCornerGroups && !fans.hasCornerGroups()) {
        // Without groups at hand or wanted after, the loop over the corners itself, chunk by
        // chunk: the same additions in the same order for each fan, without the pass and the
        // memory of grouping the corners.
        sumByCorners(fans, geometry, weights, cancelled, threads);
    } else {
        // Kept in the fans: step 6 reads the same groups wherever no fan is split below (a
        // refit's come with its topology: summed by group, no array of sums is filled).
        if (!fans.hasCornerGroups()) fans.byFan = groupCornersByFan(fans, threads);
        const Buffer<std::uint32_t>& start = fans.byFan->start;
        const Buffer<std::uint32_t>& byFan = fans.byFan->corners;
        forEachChunk(threads, fans.count(), [&](std::size_t begin, std::size_t end, std::size_t) {
            for (std::size_t fan = begin; fan < end; ++fan) {
                glm::dvec3 sum(0.0);
                double weightSum = 0.0;
                for (std::uint32_t i = start[fan]; i < start[fan + 1]; ++i) {
                    const std::uint32_t c = byFan[i];
                    if (geometry.degenerate(c / 3)) continue;
                    const double w = weights(c);
                    sum += w * geometry.normal[c / 3];
                    weightSum += w;
                }
                cancelled[fan] = cancels(sum, weightSum);
                if (!cancelled[fan]) fans.normal[fan] = sum / glm::length(sum);
            }
        });
    }

    // Split cancelled fans. The first corner keeps the fan's number, later ones get new fans.
    if (std::find(cancelled.begin(), cancelled.end(), std::uint8_t(1)) != cancelled.end()) {
        Buffer<bool> reused(fans.count(), false);
        for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c) {
            const std::uint32_t fan = fans.fanOfCorner[c];
            if (fan >= cancelled.size() || !cancelled[fan]) continue;
            const glm::dvec3& faceNormal = geometry.normal[c / 3];
            if (!reused[fan]) {
                reused[fan] = true;
                fans.normal[fan] = faceNormal;
            } else {
                fans.fanOfCorner[c] = addFan(fans, fans.vertexOfFan[fan], faceNormal);
            }
        }
    }

    // Folds: fans whose normal is below one of their faces. Most meshes have none, and then
    // nothing more is done or allocated (the first is looked for in parallel).
    const std::size_t fanCount = fans.count();
    const auto below = [&](std::size_t c) {
        return !geometry.degenerate(c / 3) && !aboveFace(fans.normal[fans.fanOfCorner[c]], geometry.normal[c / 3]);
    };
    const std::size_t firstBelow = findFirst(threads, fans.fanOfCorner.size(), below);
    Buffer<std::uint32_t> folded;  // fan numbers, increasing
    Buffer<bool> isFolded;
    for (std::size_t c = firstBelow; c < fans.fanOfCorner.size(); ++c) {
        if (!below(c)) continue;
        const std::uint32_t fan = fans.fanOfCorner[c];
        if (isFolded.empty()) isFolded.assign(fanCount, false);
        if (!isFolded[fan]) folded.push_back(fan);
        isFolded[fan] = true;
    }
    if (folded.empty()) {
        dropStaleCornerGroups(fans);
        return;
    }
    std::sort(folded.begin(), folded.end());

    // The corners of the folded fans, grouped by fan (a counting sort over those fans only).
    Buffer<std::uint32_t> start(folded.size() + 1, 0), corners;
    const auto slot = [&](std::uint32_t fan) {
        return std::size_t(std::lower_bound(folded.begin(), folded.end(), fan) - folded.begin());
    };
    for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c)
        if (const std::uint32_t fan = fans.fanOfCorner[c]; fan < fanCount && isFolded[fan]) ++start[slot(fan) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    corners.resize(start.back());
    Buffer<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t c = 0; c < fans.fanOfCorner.size(); ++c)
        if (const std::uint32_t fan = fans.fanOfCorner[c]; fan < fanCount && isFolded[fan])
            corners[fill[slot(fan)]++] = c;  // increasing within each fan

    EdgeTopology rebuilt;
    if (!topology) rebuilt = buildEdgeTopology(triangles, positions.size(), threads);
    FoldSplitter splitter(fans, triangles, geometry, topology ? *topology : rebuilt, creaseAngleRadians, weights);
    for (std::size_t i = 0; i < folded.size(); ++i)
        splitter.split(folded[i], {corners.data() + start[i], corners.data() + start[i + 1]});
    dropStaleCornerGroups(fans);
}

}  // namespace bsnormal::detail
