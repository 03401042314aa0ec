// OFF (Geomview): an optional `OFF` or `NOFF` keyword (the counts may follow on its line), the
// counts `vertices faces [edges]`, one vertex a line (`x y z`; NOFF: `x y z nx ny nz`), one face a
// line (`n i0 ... i(n-1)`, indices from 0, optionally followed by a color of 1, 3 or 4 numbers,
// which is ignored). '#' starts a comment anywhere; blank lines are skipped. The other variants
// (COFF, STOFF, 4OFF, nOFF, binary OFF) are errors.

#include "io/mesh_readers.hpp"
#include "io/text_scanner.hpp"
#include "common/vectors.hpp"

#include <algorithm>

namespace bsnormal::detail {
namespace {

class OffReader {
public:
    OffReader(std::string_view bytes, const std::string& name) : bytes_(bytes), lines_(bytes, name) {}

    Mesh read() {
        if (!nextContent()) failFile(lines_.name(), "not an OFF file: it has nothing but comments");
        readHeader();
        // The counts are the file's claim: reserve no more than its bytes can hold (the shortest
        // vertex line is "0 0 0\n", the shortest face "3 0 0 0\n"); a false claim ends in
        // "truncated" when the lines run out.
        const std::uint64_t left = bytes_.size() - lines_.offset() + 1;
        Mesh mesh;
        mesh.positions.reserve(std::min(vertexCount_, left / 6));
        if (hasNormals_) mesh.normals.reserve(std::min(vertexCount_, left / 12));
        mesh.triangles.reserve(std::min(faceCount_, left / 8));
        for (std::uint64_t v = 0; v < vertexCount_; ++v) readVertex(v, mesh);
        for (std::uint64_t f = 0; f < faceCount_; ++f) readFace(f, mesh);
        if (nextContent()) lines_.fail("unexpected data after the last face");
        return mesh;
    }

private:
    // The next line with something besides a comment, in tokens_.
    bool nextContent() {
        while (lines_.next()) {
            tokens_ = Tokens(lines_.line().substr(0, lines_.line().find('#')));
            if (!tokens_.atEnd()) return true;
        }
        return false;
    }

    void readHeader() {
        std::string_view word;
        Tokens peek = tokens_;
        peek.next(word);
        if (word == "OFF" || word == "NOFF") {
            tokens_.next(word);
            hasNormals_ = word == "NOFF";
            if (tokens_.atEnd() && !nextContent())
                failFile(lines_.name(), "truncated: no counts after " + std::string(word));
            if (Tokens rest = tokens_; rest.next(word) && word == "BINARY") lines_.fail("binary OFF is not supported");
        } else if (word.find("OFF") != std::string_view::npos) {
            lines_.fail("unsupported OFF variant " + quote(word) + " (OFF and NOFF are supported)");
        } else if (std::int64_t n; parseInteger(word, n) != NumberError::None) {
            lines_.fail("not an OFF file: it starts with " + quote(word) + " (OFF, NOFF or the counts expected)");
        }

        std::string_view count[4];
        int n = 0;
        while (n < 4 && tokens_.next(count[n])) ++n;
        if (n < 2 || n > 3) lines_.fail("bad counts line (vertices faces [edges] expected)");
        const std::int64_t vertices = lines_.toInteger(count[0], "vertex count");
        const std::int64_t faces = lines_.toInteger(count[1], "face count");
        if (n == 3) lines_.toInteger(count[2], "edge count");  // unused, but must be a number
        if (vertices < 0 || faces < 0) lines_.fail("negative count");
        if (std::uint64_t(vertices) > kMaxElements) lines_.fail("more than 4294967295 vertices");
        vertexCount_ = std::uint64_t(vertices);
        faceCount_ = std::uint64_t(faces);
    }

    void readVertex(std::uint64_t v, Mesh& mesh) {
        if (!nextContent())
            failFile(lines_.name(), "truncated: the file ends after " + std::to_string(v) + " of " +
                                        std::to_string(vertexCount_) + " vertices");
        const int expected = hasNormals_ ? 6 : 3;
        float value[6];
        int count = 0;
        std::string_view token;
        const auto what = [v] { return "vertex " + std::to_string(v); };
        while (tokens_.next(token)) {
            if (count == expected)
                lines_.fail(what() + " has more than " + std::to_string(expected) + " numbers (" + quote(token) + ")");
            value[count++] = lines_.toFloat(token, what);
        }
        if (count < expected)
            lines_.fail("truncated line: " + what() + " has " + std::to_string(count) + " numbers, " +
                        std::to_string(expected) + " expected");
        mesh.positions.push_back({value[0], value[1], value[2]});
        if (!hasNormals_) return;
        const glm::vec3 normal(value[3], value[4], value[5]);
        if (hasZeroLength(normal)) lines_.fail("normal of " + what() + " has zero length");
        mesh.normals.push_back(normal);
    }

    void readFace(std::uint64_t f, Mesh& mesh) {
        if (!nextContent())
            failFile(lines_.name(), "truncated: the file ends after " + std::to_string(f) + " of " +
                                        std::to_string(faceCount_) + " faces");
        const auto what = [f] { return "face " + std::to_string(f); };
        std::string_view token;
        tokens_.next(token);
        const std::int64_t n = lines_.toInteger(token, [&] { return "vertex count of " + what(); });
        if (n < 3) lines_.fail(what() + " has " + std::string(token) + " vertices, at least 3 needed");
        PolygonFan fan;
        for (std::int64_t k = 0; k < n; ++k) {
            if (!tokens_.next(token))
                lines_.fail("truncated line: " + what() + " has " + std::to_string(k) + " of its " + std::to_string(n) +
                            " vertex indices");
            const std::int64_t index = lines_.toInteger(token, [&] { return "vertex index of " + what(); });
            if (index < 0 || std::uint64_t(index) >= vertexCount_)
                lines_.fail(what() + " refers to vertex " + std::string(token) + ", but the file has " +
                            std::to_string(vertexCount_) + " vertices");
            if (!fan.add(static_cast<std::uint32_t>(index), mesh.triangles)) lines_.fail("more than 4294967295 triangles");
        }
        int colors = 0;
        while (tokens_.next(token)) {
            lines_.toFloat(token, [&] { return "color of " + what(); });
            ++colors;
        }
        if (colors == 2 || colors > 4)
            lines_.fail(what() + " has " + std::to_string(colors) +
                        " numbers after its indices (a color of 1, 3 or 4 numbers expected)");
    }

    std::string_view bytes_;
    TextLines lines_;
    Tokens tokens_{""};
    bool hasNormals_ = false;
    std::uint64_t vertexCount_ = 0, faceCount_ = 0;
};

}  // namespace

Mesh readOff(std::string_view bytes, const std::string& name) { return OffReader(bytes, name).read(); }

}  // namespace bsnormal::detail
