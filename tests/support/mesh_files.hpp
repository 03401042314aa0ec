#pragma once
// Helpers for the loader tests: files written into a temporary folder, binary encoders, the
// repository's test meshes, and a mesh's faces as position triples (what "the same geometry" means).

#include <bsnormal/bsnormal.hpp>

#include <catch2/catch.hpp>

#include <glm/vec3.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace bsnormal::test {

/// A folder of this test run's files, removed at exit.
inline const std::filesystem::path& scratchDir() {
    struct Dir {
        std::filesystem::path path;
        Dir() {
            path =
                std::filesystem::temp_directory_path() / ("bsnormal-tests-" + std::to_string(std::random_device{}()));
            std::filesystem::create_directories(path);
        }
        ~Dir() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    };
    static const Dir dir;
    return dir.path;
}

/// Writes `bytes` to scratchDir()/name and returns the path.
inline std::filesystem::path writeFile(const std::string& name, std::string_view bytes) {
    const std::filesystem::path path = scratchDir() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    REQUIRE(out.good());
    return path;
}

/// Writes the file and loads it.
inline Mesh loadText(const std::string& name, std::string_view bytes, const LoadOptions& options = {}) {
    return loadMesh(writeFile(name, bytes), options);
}

/// The seed paper's Monkey (Blender's Suzanne), shipped once, with bsn-render's default scene.
inline std::filesystem::path suzanne() { return BSNORMAL_SUZANNE; }

/// The real test meshes (data/meshes in the repository; sources and terms in data/README.md). A
/// missing folder fails the test that asks for it: these tests must never pass by finding nothing.
inline std::filesystem::path meshDir() {
    const std::filesystem::path dir = BSNORMAL_TEST_MESHES;
    INFO("test meshes expected in " << dir.string());
    REQUIRE(std::filesystem::is_directory(dir));
    return dir;
}

/// Little- or big-endian binary data, for PLY and STL files.
struct Binary {
    std::string bytes;
    bool bigEndian = false;

    template <class T>
    Binary& put(T value) {
        std::array<char, sizeof(T)> raw = std::bit_cast<std::array<char, sizeof(T)>>(value);
        if (bigEndian == (std::endian::native == std::endian::little)) std::reverse(raw.begin(), raw.end());
        bytes.append(raw.data(), raw.size());
        return *this;
    }
    Binary& text(std::string_view s) {
        bytes += s;
        return *this;
    }
};

using Face = std::array<glm::vec3, 3>;

/// Each triangle as its three corner positions, in order: what must match the file.
inline std::vector<Face> faces(const Mesh& mesh) {
    std::vector<Face> result;
    for (const glm::uvec3& t : mesh.triangles)
        result.push_back({mesh.positions.at(t.x), mesh.positions.at(t.y), mesh.positions.at(t.z)});
    return result;
}

/// Edges used by one triangle, and edges used by more than two (by vertex index).
struct EdgeCounts {
    std::size_t boundary = 0, nonManifold = 0;
};

inline EdgeCounts countEdges(const Mesh& mesh) {
    std::vector<std::uint64_t> edges;
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t a = t[k], b = t[(k + 1) % 3];
            edges.push_back(std::min(a, b) << 32 | std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    EdgeCounts counts;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i]) ++j;
        if (j - i == 1) ++counts.boundary;
        if (j - i > 2) ++counts.nonManifold;
        i = j;
    }
    return counts;
}

}  // namespace bsnormal::test
