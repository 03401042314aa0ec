#include "build/1b_locality.hpp"

#include "common/indices.hpp"
#include "common/parallel.hpp"

#include <glm/common.hpp>

#include <algorithm>
#include <array>

namespace bsnormal::detail {
namespace {

// The 10 low bits of x spread to every third bit (bit i to bit 3 i).
std::uint32_t spreadBits(std::uint32_t x) {
    x &= 0x3ffu;
    x = (x | (x << 16)) & 0x030000ffu;
    x = (x | (x << 8)) & 0x0300f00fu;
    x = (x | (x << 4)) & 0x030c30c3u;
    x = (x | (x << 2)) & 0x09249249u;
    return x;
}

// Where an item is gathered (or written) at random: started kAhead items before it is needed,
// so that several cache misses are in flight at once.
constexpr std::size_t kAhead = 16;
template <class T>
void prefetch(const T* p, bool write = false) {
    if (write) {
        for (std::size_t line = 0; line < sizeof(T); line += 64) __builtin_prefetch(reinterpret_cast<const char*>(p) + line, 1);
    } else {
        __builtin_prefetch(p);
    }
}

constexpr int kAxisBits = 10;
constexpr int kDigitBits = 10;  // the radix sort's digits: 1024 buckets each (their counts fit in L1)

}  // namespace

bool wantsLocalityOrder(std::span<const glm::uvec3> triangles, unsigned threads) {
    if (triangles.size() < kLocalityFewestFaces) return false;
    // Counted chunk by chunk (a count: the same for any cuts).
    const Buffer<std::uint32_t> jumps = keptBeforeChunks(threads, triangles.size() - 1, [&](std::size_t i) {
        const std::uint32_t a = triangles[i + 1][0], b = triangles[i][0];
        return (a > b ? a - b : b - a) > kLocalityWindow;
    });
    return jumps.back() > triangles.size() / 4;
}

void LocalityOrder::releaseMesh() {
    Buffer<glm::uvec3>().swap(triangles);
    Buffer<glm::vec3>().swap(positions);
    Buffer<glm::vec3>().swap(normals);
}

LocalityOrder localityOrder(const MeshView& mesh, unsigned threads) {
    const std::size_t faceCount = mesh.triangles.size(), vertexCount = mesh.positions.size();
    // The bounding cube: one scale for the three axes, so that cells are cubes (a flat mesh gets
    // its 1024 cells along its long sides, not along its thickness).
    glm::vec3 lo(0.0f), hi(0.0f);
    if (vertexCount) lo = hi = mesh.positions[0];
    for (const glm::vec3& p : mesh.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const double extent = std::max({double(hi.x) - lo.x, double(hi.y) - lo.y, double(hi.z) - lo.z});
    const double cells = double(1u << kAxisBits);
    const double scale = extent > 0.0 ? cells / extent : 0.0;
    // Each vertex's code, in one pass over the positions; a face takes its first vertex's: one
    // gather a face instead of three positions (the centroids' gathers were most of this step).
    Buffer<std::uint32_t> vertexCode(vertexCount);
    forEachChunk(threads, vertexCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t v = begin; v < end; ++v) {
            std::uint32_t code = 0;
            for (int a = 0; a < 3; ++a) {
                const double cell = std::clamp((double(mesh.positions[v][a]) - lo[a]) * scale, 0.0, cells - 1.0);
                code |= spreadBits(std::uint32_t(cell)) << a;
            }
            vertexCode[v] = code;
        }
    });
    // Key and face in one word: the radix sort on the key's bits keeps equal keys in face order.
    Buffer<std::uint64_t> keyed(faceCount);
    forEachChunk(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t f = begin; f < end; ++f) {
            if (f + kAhead < end) prefetch(&vertexCode[mesh.triangles[f + kAhead][0]]);
            keyed[f] = (std::uint64_t(vertexCode[mesh.triangles[f][0]]) << 32) | f;
        }
    });
    Buffer<std::uint32_t>().swap(vertexCode);
    // Sorted by the whole word (the face in it makes each unique): stable by key. One pass on the
    // key's top digit over the whole array, then each of its buckets alone (in the caches) on
    // the lower digits, least significant first: one pass through memory instead of one a digit.
    {
        Buffer<std::uint64_t> other(faceCount);
        constexpr int kTopShift = 32 + 2 * kDigitBits;
        std::array<std::uint32_t, (1u << kDigitBits) + 1> start{};
        for (const std::uint64_t x : keyed) ++start[std::size_t(x >> kTopShift) + 1];
        for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
        {
            std::array<std::uint32_t, (1u << kDigitBits)> next;
            std::copy(start.begin(), start.end() - 1, next.begin());
            for (const std::uint64_t x : keyed) other[next[std::size_t(x >> kTopShift)]++] = x;
        }
        forEachChunk(
            threads, start.size() - 1,
            [&](std::size_t begin, std::size_t end, std::size_t) {
                Buffer<std::uint64_t> scratch;
                for (std::size_t bucket = begin; bucket < end; ++bucket) {
                    std::uint64_t* items = other.data() + start[bucket];
                    const std::size_t n = start[bucket + 1] - start[bucket];
                    if (n < 256) {
                        std::sort(items, items + n);
                        continue;
                    }
                    scratch.resize(n);
                    std::uint64_t* from = items;
                    std::uint64_t* to = scratch.data();
                    for (int shift = 32; shift < kTopShift; shift += kDigitBits) {
                        std::array<std::uint32_t, (1u << kDigitBits) + 1> at{};
                        auto digit = [&](std::uint64_t x) { return std::size_t((x >> shift) & ((1u << kDigitBits) - 1)); };
                        for (std::size_t i = 0; i < n; ++i) ++at[digit(from[i]) + 1];
                        for (std::size_t d = 1; d < at.size(); ++d) at[d] += at[d - 1];
                        for (std::size_t i = 0; i < n; ++i) to[at[digit(from[i])]++] = from[i];
                        std::swap(from, to);
                    }
                    // Two passes: the bucket is back in `other`.
                    static_assert((kTopShift - 32) / kDigitBits == 2);
                }
            },
            1);
        keyed.swap(other);
    }

    LocalityOrder out;
    out.callerFace.resize(faceCount);
    forEachChunk(threads, faceCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) out.callerFace[i] = std::uint32_t(keyed[i]);
    });
    Buffer<std::uint64_t>().swap(keyed);
    // Vertices by first use in the new face order (one pass: the numbering is sequential).
    Buffer<std::uint32_t> renamed(vertexCount, kNone);
    out.triangles.resize(faceCount);
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < faceCount; ++i) {
        // The caller's triangles and the vertices' new names are gathered at random: fetched
        // ahead, the triangle two steps before its vertices.
        if (i + 2 * kAhead < faceCount) prefetch(&mesh.triangles[out.callerFace[i + 2 * kAhead]]);
        if (i + kAhead < faceCount) {
            const glm::uvec3& t = mesh.triangles[out.callerFace[i + kAhead]];
            for (int k = 0; k < 3; ++k) prefetch(&renamed[t[k]]);
        }
        const glm::uvec3& t = mesh.triangles[out.callerFace[i]];
        for (int k = 0; k < 3; ++k) {
            std::uint32_t& v = renamed[t[k]];
            if (v == kNone) v = next++;
            out.triangles[i][k] = v;
        }
    }
    for (std::uint32_t& v : renamed)
        if (v == kNone) v = next++;
    out.positions.resize(vertexCount);
    if (!mesh.normals.empty()) out.normals.resize(vertexCount);
    forEachChunk(threads, vertexCount, [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t v = begin; v < end; ++v) {
            out.positions[renamed[v]] = mesh.positions[v];
            if (!mesh.normals.empty()) out.normals[renamed[v]] = mesh.normals[v];
        }
    });
    return out;
}

namespace {

// Record i of `records` moved to face callerFace[i].
template <class Record>
void moveToCallerFaces(Buffer<Record>& records, std::span<const std::uint32_t> callerFace, unsigned threads) {
    Buffer<Record> moved(records.size());
    forEachChunk(threads, callerFace.size(), [&](std::size_t begin, std::size_t end, std::size_t) {
        for (std::size_t i = begin; i < end; ++i) {
            if (i + kAhead < end) prefetch(&moved[callerFace[i + kAhead]], true);  // every line of it
            moved[callerFace[i]] = records[i];
        }
    });
    records.swap(moved);
}

}  // namespace

void restoreCallerOrder(FieldStorage& storage, std::span<const std::uint32_t> callerFace, unsigned threads) {
    // Phong's records are written at the caller's faces (buildPhongRecords); they index its
    // vertex normals, numbered by fan in the renumbered mesh (per fan, whatever the numbering).
    if (storage.method == Method::Cubic) moveToCallerFaces(storage.cubic, callerFace, threads);
    // The clamped faces' list stays sorted by face, now the caller's.
    const std::size_t clamped = storage.clampedFaces.size();
    if (clamped == 0) return;
    Buffer<std::uint32_t> order(clamped);
    for (std::size_t i = 0; i < clamped; ++i) order[i] = std::uint32_t(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return callerFace[storage.clampedFaces[a]] < callerFace[storage.clampedFaces[b]];
    });
    Buffer<std::uint32_t> faces(clamped);
    Buffer<glm::vec3> normals(clamped);
    for (std::size_t i = 0; i < clamped; ++i) {
        faces[i] = callerFace[storage.clampedFaces[order[i]]];
        normals[i] = storage.clampedNormals[order[i]];
    }
    storage.clampedFaces.swap(faces);
    storage.clampedNormals.swap(normals);
}

}  // namespace bsnormal::detail
