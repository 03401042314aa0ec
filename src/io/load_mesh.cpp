// loadMesh: read the file (a regular file only, nothing else opened), pick the reader by the
// extension, check the content is that format, read, reject a mesh without faces, weld.

#include "io/mesh_readers.hpp"

#include <bsnormal/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace bsnormal {
namespace detail {

void failFile(const std::string& name, const std::string& what) { throw Error("bsnormal: " + name + ": " + what); }

void failLine(const std::string& name, std::size_t line, const std::string& what) {
    throw Error("bsnormal: " + name + ":" + std::to_string(line) + ": " + what);
}

void failByte(const std::string& name, std::size_t offset, const std::string& what) {
    throw Error("bsnormal: " + name + ": byte " + std::to_string(offset) + ": " + what);
}

std::string hexByte(unsigned char byte) {
    const char* digits = "0123456789abcdef";
    return {'0', 'x', digits[byte >> 4], digits[byte & 15]};
}

std::string formatNumber(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

std::string quote(std::string_view token) {
    constexpr std::size_t kShown = 40;  // a message must stay short even for a 1 GB token
    std::string s = "'";
    for (std::size_t i = 0; i < std::min(token.size(), kShown); ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f)
            s += char(c);
        else
            s += "\\x" + hexByte(c).substr(2);
    }
    if (token.size() > kShown) s += "...";
    return s + "'";
}

std::uint64_t SeededHash::seed() noexcept {
    static const std::uint64_t value = [] {
        try {
            std::random_device device;
            return std::uint64_t(device()) << 32 | device();
        } catch (...) {  // no entropy source: the clock still differs between runs
            return std::uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
        }
    }();
    return value;
}

namespace {

// Key of a vertex in the weld grid: three cell coordinates (or, for distance 0, the position
// bits) and, when the mesh has normals, the normal's bits: vertices with different normals are
// never merged, so they never share a key and never lengthen each other's searches.
using WeldKey = std::array<std::uint64_t, 5>;

WeldKey weldKey(const double cell[3], const glm::vec3* normal) {
    WeldKey key{};
    for (int a = 0; a < 3; ++a) key[a] = std::bit_cast<std::uint64_t>(cell[a] + 0.0);  // -0 is +0
    if (normal) {
        key[3] = keyBits(normal->x) | keyBits(normal->y) << 32;
        key[4] = keyBits(normal->z);
    }
    return key;
}

}  // namespace

// Each vertex, in file order, merges into the lowest-numbered kept vertex within `distance`, or
// is kept. Kept vertices with the same normal are more than `distance` apart, so a grid cell of
// side `distance` holds at most 8 of them and each search of the 27 cells around a vertex is
// bounded: linear time however the vertices cluster.
void weldVertices(Mesh& mesh, float distance) {
    const std::size_t n = mesh.positions.size();
    const bool hasNormals = !mesh.normals.empty();
    const double d = distance;
    auto cellOf = [&](std::uint32_t v, double cell[3]) {
        for (int a = 0; a < 3; ++a)
            cell[a] = d > 0.0 ? std::floor(double(mesh.positions[v][a]) / d) : double(mesh.positions[v][a]);
    };
    auto keyOf = [&](std::uint32_t v) {
        double cell[3];
        cellOf(v, cell);
        return weldKey(cell, hasNormals ? &mesh.normals[v] : nullptr);
    };
    IdTable firstInCell(n);                           // the first kept vertex of each occupied cell
    std::vector<std::uint32_t> nextInCell(n, kNone);  // the next kept vertex in the same cell
    std::vector<std::uint32_t> keptAs(n, kNone);      // each vertex's kept vertex

    for (std::uint32_t v = 0; v < n; ++v) {
        const glm::dvec3 p(mesh.positions[v]);
        const glm::vec3* normal = hasNormals ? &mesh.normals[v] : nullptr;
        double cell[3];
        cellOf(v, cell);
        std::uint32_t best = kNone;
        if (d == 0.0) {
            best = firstInCell.find(weldKey(cell, normal), keyOf);
        } else {
            // The neighbour cells; far from the origin cell +- 1 may round to the cell itself.
            double around[3][3];
            int count[3];
            for (int a = 0; a < 3; ++a) {
                count[a] = 0;
                for (const double c : {cell[a] - 1.0, cell[a], cell[a] + 1.0})
                    if (count[a] == 0 || around[a][count[a] - 1] != c) around[a][count[a]++] = c;
            }
            for (int i = 0; i < count[0]; ++i)
                for (int j = 0; j < count[1]; ++j)
                    for (int k = 0; k < count[2]; ++k) {
                        const double neighbour[3] = {around[0][i], around[1][j], around[2][k]};
                        for (std::uint32_t q = firstInCell.find(weldKey(neighbour, normal), keyOf); q != kNone;
                             q = nextInCell[q]) {
                            const glm::dvec3 e = glm::dvec3(mesh.positions[q]) - p;
                            if (e.x * e.x + e.y * e.y + e.z * e.z <= d * d) best = std::min(best, q);
                        }
                    }
        }
        if (best != kNone) {
            keptAs[v] = best;
            continue;
        }
        keptAs[v] = v;
        const WeldKey key = weldKey(cell, normal);
        if (const std::uint32_t first = firstInCell.find(key, keyOf); first == kNone) {
            firstInCell.insert(key, v);
        } else {  // append, so that a cell's list stays in vertex order
            std::uint32_t last = first;
            while (nextInCell[last] != kNone) last = nextInCell[last];
            nextInCell[last] = v;
        }
    }

    // Renumber: the kept vertices in their order.
    std::vector<std::uint32_t> newIndex(n, kNone);
    std::uint32_t kept = 0;
    for (std::uint32_t v = 0; v < n; ++v)
        if (keptAs[v] == v) {
            newIndex[v] = kept;
            mesh.positions[kept] = mesh.positions[v];
            if (hasNormals) mesh.normals[kept] = mesh.normals[v];
            ++kept;
        }
    mesh.positions.resize(kept);
    if (hasNormals) mesh.normals.resize(kept);
    for (glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) t[k] = newIndex[keptAs[t[k]]];
}

namespace {

const char* formatName(MeshFormat format) {
    switch (format) {
    case MeshFormat::Obj:
        return "OBJ";
    case MeshFormat::Ply:
        return "PLY";
    case MeshFormat::Off:
        return "OFF";
    case MeshFormat::Stl:
        return "STL";
    }
    return "?";
}

bool startsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

// The format the bytes unmistakably are, by their first statement, or none. Used only to say
// "this .obj file is a PLY file"; each reader checks its own format fully.
std::optional<MeshFormat> recognize(std::string_view bytes) {
    if (hasBinaryStlSize(bytes)) return MeshFormat::Stl;
    if (startsWith(bytes, "ply\n") || startsWith(bytes, "ply\r\n")) return MeshFormat::Ply;
    // The first word after blank and '#' comment lines (OBJ and OFF both have those).
    std::size_t at = 0;
    while (at < bytes.size()) {
        const std::size_t end = std::min(bytes.find('\n', at), bytes.size());
        std::string_view line = bytes.substr(at, end - at);
        at = end + 1;
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string_view::npos || line[first] == '#') continue;
        line.remove_prefix(first);
        const std::string_view word = line.substr(0, line.find_first_of(" \t\r"));
        for (std::string_view off : {"OFF", "NOFF", "COFF", "CNOFF", "STOFF", "4OFF", "nOFF"})
            if (word == off) return MeshFormat::Off;
        if (word == "solid") return MeshFormat::Stl;
        for (std::string_view obj : {"v", "vn", "vt", "f", "o", "g", "mtllib", "usemtl"})
            if (word == obj) return MeshFormat::Obj;
        return std::nullopt;
    }
    return std::nullopt;
}

}  // namespace

Mesh parseMesh(std::string_view bytes, MeshFormat format, const std::string& name, const LoadOptions& options) {
    if (!std::isfinite(options.weldDistance))
        throw Error("bsnormal: LoadOptions::weldDistance must be finite, got " +
                    detail::formatNumber(options.weldDistance));
    if (bytes.empty()) failFile(name, "empty file");
    if (const auto actual = recognize(bytes); actual && *actual != format)
        failFile(name, std::string("the file is ") + formatName(*actual) + ", not " + formatName(format) +
                           " as its name says");
    Mesh mesh;
    switch (format) {
    case MeshFormat::Obj:
        mesh = readObj(bytes, name, options.keepNormals);
        break;
    case MeshFormat::Ply:
        mesh = readPly(bytes, name);
        break;
    case MeshFormat::Off:
        mesh = readOff(bytes, name);
        break;
    case MeshFormat::Stl:
        mesh = readStl(bytes, name);
        break;
    }
    if (mesh.triangles.empty())
        failFile(name, "no faces (" + std::to_string(mesh.positions.size()) + " vertices and no face)");
    if (!options.keepNormals) mesh.normals = {};
    if (options.weldDistance >= 0.0f) weldVertices(mesh, options.weldDistance);
    return mesh;
}

}  // namespace detail

namespace {

detail::MeshFormat formatOf(const std::filesystem::path& path, const std::string& name) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
    if (extension == ".obj") return detail::MeshFormat::Obj;
    if (extension == ".ply") return detail::MeshFormat::Ply;
    if (extension == ".off") return detail::MeshFormat::Off;
    if (extension == ".stl") return detail::MeshFormat::Stl;
    detail::failFile(name,
                     "unsupported file type " + detail::quote(extension) + " (.obj, .ply, .off or .stl expected)");
}

// The whole file. Only a regular file is opened: a device, FIFO or directory could block, never
// end (/dev/zero) or hold nothing a mesh is. The buffer is not zero-filled first: for a large
// file, touching its pages twice costs more than the parse.
struct FileBytes {
    std::unique_ptr<char[]> data;
    std::size_t size = 0;
    std::string_view view() const { return {data.get(), size}; }
};

FileBytes readFile(const std::filesystem::path& path, const std::string& name) {
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (error) detail::failFile(name, "cannot read the file (" + error.message() + ")");
    if (!std::filesystem::is_regular_file(status)) detail::failFile(name, "not a regular file");
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    if (error) detail::failFile(name, "cannot read the file (" + error.message() + ")");
    std::ifstream in(path, std::ios::binary);
    if (!in) detail::failFile(name, "cannot open the file");
    FileBytes bytes;
    try {
        bytes.data = std::make_unique_for_overwrite<char[]>(std::size_t(size));
    } catch (const std::bad_alloc&) {
        detail::failFile(name, "the file (" + std::to_string(size) + " bytes) does not fit in memory");
    }
    bytes.size = std::size_t(size);
    in.read(bytes.data.get(), std::streamsize(size));
    if (std::uintmax_t(in.gcount()) != size || in.peek() != std::char_traits<char>::eof())
        detail::failFile(name, "the file changed while it was read");
    return bytes;
}

}  // namespace

Mesh loadMesh(const std::filesystem::path& path, const LoadOptions& options) {
    const std::string name = path.string();
    const detail::MeshFormat format = formatOf(path, name);
    const FileBytes bytes = readFile(path, name);
    return detail::parseMesh(bytes.view(), format, name, options);
}

}  // namespace bsnormal
