// STL, binary (80-byte header, little-endian triangle count, 50 bytes a triangle) or ASCII
// (solid ... endsolid, keywords in any case). A file is binary when its size is exactly what its
// count needs, even if it starts with "solid" (some exporters write that into binary headers);
// else ASCII when it starts with "solid" and holds text. STL stores each triangle's corners
// separately: corners at identical positions become one vertex. Facet normals are ignored (often
// zero or wrong), so they are only checked for being numbers.

#include "io/mesh_readers.hpp"
#include "io/text_scanner.hpp"

#include <algorithm>
#include <cmath>

namespace bsnormal::detail {
namespace {

// Binary STL: an 80-byte header, the triangle count (uint32 at byte 80), then 50 bytes a triangle.
constexpr std::size_t kCountOffset = 80, kHeaderBytes = kCountOffset + 4, kTriangleBytes = 50;

std::uint32_t littleEndian32(std::string_view bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
}

bool equalNoCase(std::string_view a, std::string_view b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return asciiLower(x) == asciiLower(y); });
}

// Control bytes other than tabs and line ends: a binary header that happens to start with "solid".
bool hasBinaryBytes(std::string_view bytes) {
    return std::any_of(bytes.begin(), bytes.end(), [](char c) {
        const auto b = static_cast<unsigned char>(c);
        return (b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7f;
    });
}

Mesh readBinary(std::string_view bytes, const std::string& name) {
    const std::uint32_t count = littleEndian32(bytes, kCountOffset);
    Mesh mesh;
    mesh.positions.reserve(3 * std::size_t(count));
    mesh.triangles.reserve(count);
    for (std::uint32_t t = 0; t < count; ++t) {
        const std::size_t base = kHeaderBytes + kTriangleBytes * std::size_t(t) + 12;  // past the facet normal
        for (std::uint32_t k = 0; k < 3; ++k) {
            glm::vec3 p;
            for (int a = 0; a < 3; ++a) {
                const std::size_t at = base + 12 * k + 4 * a;
                p[a] = std::bit_cast<float>(littleEndian32(bytes, at));
                if (!std::isfinite(p[a]))
                    failByte(name, at,
                             "vertex " + std::to_string(k) + " of triangle " + std::to_string(t) + " is not finite (" +
                                 formatNumber(p[a]) + ")");
            }
            mesh.positions.push_back(p);
        }
        mesh.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
    }
    return mesh;
}

class AsciiReader {
public:
    AsciiReader(std::string_view bytes, const std::string& name) : lines_(bytes, name) {}

    Mesh read() {
        bool inSolid = false;
        while (nextLine()) {
            std::string_view keyword;
            tokens_.next(keyword);
            if (!inSolid) {
                if (!equalNoCase(keyword, "solid")) lines_.fail("expected 'solid', found " + quote(keyword));
                inSolid = true;  // the rest of the line is the solid's name
            } else if (equalNoCase(keyword, "endsolid")) {
                inSolid = false;
            } else if (equalNoCase(keyword, "facet")) {
                readFacet();
            } else {
                lines_.fail("expected 'facet' or 'endsolid', found " + quote(keyword));
            }
        }
        if (inSolid) failFile(lines_.name(), "truncated: the file ends inside a solid (no endsolid)");
        return std::move(mesh_);
    }

private:
    // The next non-blank line, in tokens_.
    bool nextLine() {
        while (lines_.next()) {
            tokens_ = Tokens(lines_.line());
            if (!tokens_.atEnd()) return true;
        }
        return false;
    }

    void expectLine(std::string_view first, std::string_view second = {}) {
        if (!nextLine()) failFile(lines_.name(), "truncated: the file ends inside a facet");
        std::string_view a, b;
        tokens_.next(a);
        if (!equalNoCase(a, first) || (!second.empty() && (!tokens_.next(b) || !equalNoCase(b, second))) ||
            !tokens_.atEnd())
            lines_.fail("expected '" + std::string(first) + (second.empty() ? "" : " ") + std::string(second) +
                        "', found " + quote(lines_.line()));
    }

    // "facet normal nx ny nz", "outer loop", three "vertex x y z", "endloop", "endfacet".
    void readFacet() {
        std::string_view word;
        if (!tokens_.next(word) || !equalNoCase(word, "normal")) lines_.fail("expected 'facet normal'");
        for (int a = 0; a < 3; ++a) {
            float ignored;
            if (!tokens_.next(word))
                lines_.fail("truncated line: facet normal has " + std::to_string(a) + " numbers, 3 expected");
            if (const NumberError e = parseFloat(word, ignored);
                e == NumberError::Syntax || e == NumberError::OutOfRange)
                lines_.fail(describe(e, word, "facet normal"));
        }
        if (!tokens_.atEnd()) lines_.fail("facet normal has more than 3 numbers");
        expectLine("outer", "loop");
        const std::uint32_t first = static_cast<std::uint32_t>(mesh_.positions.size());
        for (int k = 0; k < 3; ++k) {
            if (!nextLine()) failFile(lines_.name(), "truncated: the file ends inside a facet");
            tokens_.next(word);
            if (equalNoCase(word, "endloop"))
                lines_.fail("facet has " + std::to_string(k) + " vertices; STL facets are triangles");
            if (!equalNoCase(word, "vertex")) lines_.fail("expected 'vertex', found " + quote(word));
            glm::vec3 p;
            for (int a = 0; a < 3; ++a) {
                if (!tokens_.next(word))
                    lines_.fail("truncated line: vertex has " + std::to_string(a) + " coordinates, 3 expected");
                p[a] = lines_.toFloat(word, "vertex");
            }
            if (!tokens_.atEnd()) lines_.fail("vertex has more than 3 coordinates");
            mesh_.positions.push_back(p);
        }
        if (!nextLine()) failFile(lines_.name(), "truncated: the file ends inside a facet");
        tokens_.next(word);
        if (equalNoCase(word, "vertex")) lines_.fail("facet has more than 3 vertices; STL facets are triangles");
        if (!equalNoCase(word, "endloop") || !tokens_.atEnd())
            lines_.fail("expected 'endloop', found " + quote(lines_.line()));
        expectLine("endfacet");
        if (mesh_.triangles.size() == kMaxElements) lines_.fail("more than 4294967295 triangles");
        mesh_.triangles.push_back({first, first + 1, first + 2});
    }

    TextLines lines_;
    Tokens tokens_{""};
    Mesh mesh_;
};

}  // namespace

bool hasBinaryStlSize(std::string_view bytes) {
    return bytes.size() >= kHeaderBytes &&
           kHeaderBytes + kTriangleBytes * std::uint64_t(littleEndian32(bytes, kCountOffset)) == bytes.size();
}

Mesh readStl(std::string_view bytes, const std::string& name) {
    const bool startsWithSolid = bytes.size() >= 5 && equalNoCase(bytes.substr(0, 5), "solid");
    Mesh mesh;
    if (hasBinaryStlSize(bytes)) {
        mesh = readBinary(bytes, name);
    } else if (startsWithSolid && !hasBinaryBytes(bytes.substr(0, 1024))) {
        mesh = AsciiReader(bytes, name).read();
    } else if (bytes.size() < kHeaderBytes) {
        failFile(name, "not an STL file: " + std::to_string(bytes.size()) +
                           " bytes are too few for binary STL (84 at least), and it does not start with 'solid'");
    } else {
        const std::uint64_t count = littleEndian32(bytes, kCountOffset), needed = kHeaderBytes + kTriangleBytes * count;
        failFile(name, std::string(needed > bytes.size() ? "truncated binary STL" : "binary STL with extra bytes") +
                           ": its header says " + std::to_string(count) + " triangles, " + std::to_string(needed) +
                           " bytes, but the file has " + std::to_string(bytes.size()));
    }
    weldVertices(mesh, 0.0f);
    return mesh;
}

}  // namespace bsnormal::detail
