// OBJ: `v`, `vn` and `f` make the mesh (polygons as fans from their first corner); `vt` is
// checked and ignored; names, groups, smoothing groups, materials, points and lines are ignored,
// and no file they name is opened. Free-form geometry and unknown statements are errors: ignoring
// them could drop surfaces the file has.

#include "io/mesh_readers.hpp"
#include "io/text_scanner.hpp"
#include "common/vectors.hpp"

#include <algorithm>
#include <vector>

namespace bsnormal::detail {
namespace {

constexpr std::string_view kIgnored[] = {"g",      "o",      "s",          "mg",        "usemtl",   "mtllib",
                                         "usemap", "maplib", "lod",        "bevel",     "c_interp", "d_interp",
                                         "ctech",  "stech",  "shadow_obj", "trace_obj", "l",        "p"};
constexpr std::string_view kFreeForm[] = {"vp",   "cstype", "deg",  "bmat", "step", "curv", "curv2", "surf",
                                          "parm", "trim",   "hole", "scrv", "sp",   "end",  "con"};

bool contains(std::span<const std::string_view> list, std::string_view word) {
    return std::find(list.begin(), list.end(), word) != list.end();
}

class ObjReader {
public:
    ObjReader(std::string_view bytes, const std::string& name, bool keepNormals)
        : lines_(bytes, name), everyCornerHasNormal_(keepNormals) {}

    Mesh read() {
        while (lines_.next()) {
            const std::string_view line = lines_.line().substr(0, lines_.line().find('#'));
            Tokens tokens(line);
            std::string_view keyword;
            if (!tokens.next(keyword)) continue;
            if (const auto last = line.find_last_not_of(" \t"); line[last] == '\\')
                lines_.fail("line continuation ('\\' at the end of a line) is not supported");
            if (keyword == "v")
                readPosition(tokens);
            else if (keyword == "vn")
                readNormal(tokens);
            else if (keyword == "vt")
                readTexcoord(tokens);
            else if (keyword == "f")
                readFace(tokens);
            else if (contains(kFreeForm, keyword))
                lines_.fail("free-form geometry (" + quote(keyword) + ") is not supported");
            else if (!contains(kIgnored, keyword))
                lines_.fail("unknown statement " + quote(keyword));
        }
        if (everyCornerHasNormal_ && !triangles_.empty()) return withFileNormals();
        Mesh mesh;
        mesh.positions = std::move(positions_);
        mesh.triangles = std::move(triangles_);
        return mesh;
    }

private:
    struct Corner {
        std::uint32_t position, normal;
    };

    // "v x y z", "v x y z w" (w only weighs free-form geometry) or "v x y z r g b" (a color).
    void readPosition(Tokens& tokens) {
        float value[6];
        int count = 0;
        std::string_view token;
        while (tokens.next(token)) {
            if (count == 6) lines_.fail("vertex has more than 6 numbers (x y z, x y z w or x y z r g b expected)");
            value[count++] = lines_.toFloat(token, "vertex");
        }
        if (count < 3) lines_.fail("truncated line: vertex has " + std::to_string(count) + " coordinates, 3 expected");
        if (count == 5) lines_.fail("vertex has 5 numbers (x y z, x y z w or x y z r g b expected)");
        if (positions_.size() == kMaxElements) lines_.fail("more than 4294967295 vertices");
        positions_.push_back({value[0], value[1], value[2]});
    }

    void readNormal(Tokens& tokens) {
        const glm::vec3 n = readTriple(tokens, "normal");
        if (hasZeroLength(n)) lines_.fail("normal has zero length");
        normals_.push_back(n);
    }

    // "vt u [v [w]]": not used, but a malformed one is still a malformed file.
    void readTexcoord(Tokens& tokens) {
        int count = 0;
        std::string_view token;
        while (tokens.next(token)) {
            if (count == 3) lines_.fail("texture coordinate has more than 3 numbers");
            lines_.toFloat(token, "texture coordinate");
            ++count;
        }
        if (count == 0) lines_.fail("truncated line: texture coordinate has no numbers");
        ++texcoordCount_;
    }

    glm::vec3 readTriple(Tokens& tokens, const char* what) {
        float value[3];
        int count = 0;
        std::string_view token;
        while (tokens.next(token)) {
            if (count == 3) lines_.fail(std::string(what) + " has more than 3 numbers");
            value[count++] = lines_.toFloat(token, what);
        }
        if (count < 3)
            lines_.fail("truncated line: " + std::string(what) + " has " + std::to_string(count) +
                        " numbers, 3 expected");
        return {value[0], value[1], value[2]};
    }

    // A polygon of any size, split into the fan (0, i, i + 1) as it is read: no corner list is
    // kept, so a huge polygon costs what its triangles cost.
    void readFace(Tokens& tokens) {
        std::size_t count = 0;
        Corner first{}, previous{};
        std::string_view token;
        while (tokens.next(token)) {
            const Corner corner = readCorner(token);
            if (count == 0) first = corner;
            if (count >= 2) addTriangle(first, previous, corner);
            previous = corner;
            ++count;
        }
        if (count < 3)
            lines_.fail("face has " + std::to_string(count) + (count == 1 ? " vertex" : " vertices") +
                        ", at least 3 needed");
    }

    // "v", "v/vt", "v//vn" or "v/vt/vn".
    Corner readCorner(std::string_view token) {
        const std::size_t slash = token.find('/');
        const std::string_view position = token.substr(0, slash);
        std::string_view texcoord, normal;
        bool hasNormal = false;
        if (slash != std::string_view::npos) {
            const std::string_view rest = token.substr(slash + 1);
            const std::size_t second = rest.find('/');
            texcoord = rest.substr(0, second);
            if (second != std::string_view::npos) {
                normal = rest.substr(second + 1);
                hasNormal = true;
                if (normal.empty() || normal.find('/') != std::string_view::npos)
                    lines_.fail("bad face vertex " + quote(token) + " (v, v/vt, v//vn or v/vt/vn expected)");
            } else if (texcoord.empty()) {
                lines_.fail("bad face vertex " + quote(token) + " (v, v/vt, v//vn or v/vt/vn expected)");
            }
        }
        if (position.empty()) lines_.fail("face vertex " + quote(token) + " has no vertex index");
        Corner corner;
        corner.position = resolve(position, positions_.size(), "vertex", "vertices");
        if (!texcoord.empty()) resolve(texcoord, texcoordCount_, "texture coordinate", "texture coordinates");
        corner.normal = hasNormal ? resolve(normal, normals_.size(), "normal", "normals") : kNone;
        return corner;
    }

    // OBJ indices count from 1; negative ones count back from the last element read so far.
    std::uint32_t resolve(std::string_view token, std::size_t defined, const char* kind, const char* plural) {
        const std::int64_t index = lines_.toInteger(token, [&] { return std::string(kind) + " index of face"; });
        if (index == 0) lines_.fail(std::string(kind) + " index 0 in face: OBJ indices start at 1");
        const std::int64_t zeroBased = index > 0 ? index - 1 : std::int64_t(defined) + index;
        if (zeroBased < 0 || zeroBased >= std::int64_t(defined))
            lines_.fail(std::string(kind) + " index " + std::string(token) +
                        " in face is out of range: " + std::to_string(defined) + " " + plural + " so far");
        return static_cast<std::uint32_t>(zeroBased);
    }

    void addTriangle(const Corner& a, const Corner& b, const Corner& c) {
        if (triangles_.size() == kMaxElements) lines_.fail("more than 4294967295 triangles");
        triangles_.push_back({a.position, b.position, c.position});
        if (!everyCornerHasNormal_) return;
        if (a.normal == kNone || b.normal == kNone || c.normal == kNone) {
            everyCornerHasNormal_ = false;
            cornerNormals_ = {};
            return;
        }
        cornerNormals_.push_back({a.normal, b.normal, c.normal});
    }

    // Normals belong to corners in OBJ, to vertices in a Mesh: one vertex per distinct
    // (position, normal value) pair, numbered in order of first use.
    Mesh withFileNormals() const {
        auto valueKey = [&](std::uint32_t i) {
            const glm::vec3& n = normals_[i];
            return std::array<std::uint64_t, 2>{keyBits(n.x) | keyBits(n.y) << 32, keyBits(n.z)};
        };
        IdTable firstWithValue(normals_.size());
        std::vector<std::uint32_t> normalId(normals_.size());
        for (std::uint32_t i = 0; i < normals_.size(); ++i) {
            normalId[i] = firstWithValue.find(valueKey(i), valueKey);
            if (normalId[i] == IdTable::kEmpty) firstWithValue.insert(valueKey(i), normalId[i] = i);
        }

        Mesh mesh;
        mesh.triangles.resize(triangles_.size());
        std::vector<std::array<std::uint64_t, 1>> pairOf;  // of each new vertex: position << 32 | normal
        auto pairKey = [&](std::uint32_t v) { return pairOf[v]; };
        IdTable vertexOf(3 * triangles_.size());
        for (std::size_t t = 0; t < triangles_.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t p = triangles_[t][k], n = normalId[cornerNormals_[t][k]];
                const std::array<std::uint64_t, 1> key{std::uint64_t(p) << 32 | n};
                std::uint32_t v = vertexOf.find(key, pairKey);
                if (v == IdTable::kEmpty) {
                    if (mesh.positions.size() == kMaxElements)
                        failFile(lines_.name(), "more than 4294967295 distinct (vertex, normal) pairs");
                    v = std::uint32_t(mesh.positions.size());
                    pairOf.push_back(key);
                    vertexOf.insert(key, v);
                    mesh.positions.push_back(positions_[p]);
                    mesh.normals.push_back(normals_[n]);
                }
                mesh.triangles[t][k] = v;
            }
        return mesh;
    }

    TextLines lines_;
    std::vector<glm::vec3> positions_, normals_;
    std::size_t texcoordCount_ = 0;
    std::vector<glm::uvec3> triangles_;
    std::vector<glm::uvec3> cornerNormals_;  // normal index of each corner, while every corner has one
    bool everyCornerHasNormal_;               // so far, and the normals are wanted at all
};

}  // namespace

Mesh readObj(std::string_view bytes, const std::string& name, bool keepNormals) {
    return ObjReader(bytes, name, keepNormals).read();
}

}  // namespace bsnormal::detail
