// loadMesh: read the file (a regular file only, nothing else opened), pick the reader by the
// extension, check the content is that format, read, reject a mesh without faces, weld
// (io/weld.cpp). The readers are io/read_*.cpp; their messages io/messages.cpp.

#include "io/mesh_readers.hpp"

#include <bsnormal/error.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace bsnormal {
namespace detail {

// The hash tables' seed (mesh_readers.hpp): random per process, so that no file can be crafted
// to collide every key.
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
    std::transform(extension.begin(), extension.end(), extension.begin(), detail::asciiLower);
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
