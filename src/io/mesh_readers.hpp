#pragma once
// The mesh file readers: each parses one format from bytes in memory (so that a fuzzer needs no
// files) and throws Error naming `name` and the line or byte offset of what is wrong.

#include "common/indices.hpp"

#include <bsnormal/mesh.hpp>

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace bsnormal::detail {

enum class MeshFormat : std::uint8_t { Obj, Ply, Off, Stl };

/// What loadMesh does once it has the file's bytes: checks that they are `format`, reads them,
/// rejects a mesh without faces and welds as `options` says.
Mesh parseMesh(std::string_view bytes, MeshFormat format, const std::string& name, const LoadOptions& options);

/// The readers, as parseMesh calls them: the bytes are not empty. They return what the file
/// says (STL corners merged by identical position), possibly without faces. `keepNormals`: as
/// LoadOptions::keepNormals (the other formats' normals are per vertex: parseMesh drops them).
Mesh readObj(std::string_view bytes, const std::string& name, bool keepNormals);
Mesh readPly(std::string_view bytes, const std::string& name);
Mesh readOff(std::string_view bytes, const std::string& name);
Mesh readStl(std::string_view bytes, const std::string& name);

/// Whether the bytes have binary STL's size: 84 + 50 n bytes for the triangle count n at byte 80.
bool hasBinaryStlSize(std::string_view bytes);

/// Merges vertices within `distance` (>= 0, finite) as LoadOptions::weldDistance describes;
/// removes the merged ones and renumbers the triangles. Expected linear time.
void weldVertices(Mesh& mesh, float distance);

/// The most vertices and triangles a mesh may have: indices are 32-bit.
inline constexpr std::uint64_t kMaxElements = 0xffffffffu;

/// A polygon split into the fan of triangles (first, previous, v) from its first corner, as the
/// OFF and PLY readers store faces: add() each corner in order.
struct PolygonFan {
    std::uint32_t first = 0, previous = 0;
    std::uint64_t corners = 0;
    /// Adds the next corner and, from the third on, its triangle. False, adding nothing, when the
    /// mesh already has kMaxElements triangles.
    bool add(std::uint32_t v, std::vector<glm::uvec3>& triangles) {
        if (corners == 0) first = v;
        if (corners >= 2) {
            if (triangles.size() == kMaxElements) return false;
            triangles.push_back({first, previous, v});
        }
        previous = v;
        ++corners;
        return true;
    }
};

/// Messages: "bsnormal: <name>: <what>", "bsnormal: <name>:<line>: <what>",
/// "bsnormal: <name>: byte <offset>: <what>".
[[noreturn]] void failFile(const std::string& name, const std::string& what);
[[noreturn]] void failLine(const std::string& name, std::size_t line, const std::string& what);
[[noreturn]] void failByte(const std::string& name, std::size_t offset, const std::string& what);

/// A token from the file for a message: in quotes, shortened when long, unprintable bytes as \xNN.
std::string quote(std::string_view token);
/// "0x0a".
std::string hexByte(unsigned char byte);
/// A value for a message, shortest form: "1e+300", "nan", "-inf", "0.25".
std::string formatNumber(double value);

/// A hash for keys that come from the file, mixed with a per-process random seed: a crafted file
/// cannot know which keys collide, so hash tables over its data stay linear time.
struct SeededHash {
    template <std::size_t N>
    std::size_t operator()(const std::array<std::uint64_t, N>& words) const noexcept {
        std::uint64_t h = seed();
        for (const std::uint64_t w : words) h = mix(h ^ w);
        return static_cast<std::size_t>(h);
    }
    static std::uint64_t seed() noexcept;
    /// The splitmix64 finalizer: every input bit affects every output bit.
    static std::uint64_t mix(std::uint64_t x) noexcept {
        x += 0x9e3779b97f4a7c15u;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9u;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebu;
        return x ^ (x >> 31);
    }
};

/// A hash set of 32-bit ids (of vertices, say) whose keys are computed from the ids when needed,
/// so that it holds nothing but the ids: 8 to 16 bytes per entry, no allocation per entry. Open
/// addressing with linear probing, sized once for at most `capacity` entries (load <= 1/2).
class IdTable {
public:
    static constexpr std::uint32_t kEmpty = kNone;

    explicit IdTable(std::size_t capacity)
        : slots_(std::bit_ceil(2 * capacity + 2), kEmpty), mask_(slots_.size() - 1) {}

    /// The id whose key is `key`, or kEmpty; `keyOf(id)` is an id's key.
    template <class Key, class KeyOf>
    std::uint32_t find(const Key& key, const KeyOf& keyOf) const {
        for (std::size_t i = SeededHash{}(key)&mask_;; i = (i + 1) & mask_)
            if (slots_[i] == kEmpty || keyOf(slots_[i]) == key) return slots_[i];
    }
    /// Adds `id` with key `key`, which must not be in the table yet.
    template <class Key>
    void insert(const Key& key, std::uint32_t id) {
        std::size_t i = SeededHash{}(key)&mask_;
        while (slots_[i] != kEmpty) i = (i + 1) & mask_;
        slots_[i] = id;
    }

private:
    std::vector<std::uint32_t> slots_;
    std::size_t mask_;
};

/// ASCII lower case, independent of the locale (file extensions, STL keywords).
inline char asciiLower(char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; }

/// The bits of a float for a hash key, with -0 taken as +0 (they are the same position).
inline std::uint64_t keyBits(float value) { return std::bit_cast<std::uint32_t>(value + 0.0f); }

}  // namespace bsnormal::detail
