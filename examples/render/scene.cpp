#include "scene.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace bsn_render {
namespace {

/// The tokens of one statement, read left to right; every failure names file, line and statement.
class Statement {
public:
    Statement(std::vector<std::string_view> tokens, std::string where)
        : tokens_(std::move(tokens)), where_(std::move(where)) {}

    std::string_view keyword() const { return tokens_.front(); }
    bool done() const { return next_ == tokens_.size(); }
    bool nextIsNumber() const { return !done() && parseFloat(tokens_[next_]).has_value(); }

    [[noreturn]] void fail(const std::string& message) const {
        throw SceneError(where_ + ": " + std::string(keyword()) + ": " + message);
    }

    std::string_view word(const std::string& what) {
        if (done()) fail("expected " + what + " at the end of the line");
        return tokens_[next_++];
    }

    float number(const std::string& what) {
        if (done()) fail("expected " + what + " (a number) at the end of the line");
        const std::string_view token = tokens_[next_++];
        const std::optional<float> value = parseFloat(token);
        if (!value) fail("expected " + what + " (a finite number), got '" + std::string(token) + "'");
        return *value;
    }

    float number(const std::string& what, float low, float high) {
        const float value = number(what);
        if (!(value >= low && value <= high))
            fail(what + " must be in [" + format(low) + ", " + format(high) + "], got " + format(value));
        return value;
    }

    glm::vec3 vec3(const std::string& what) {
        glm::vec3 v;
        for (int i = 0; i < 3; ++i) v[i] = number(what + " (3 numbers)");
        return v;
    }

    /// One number for grey or three for r g b, each in [low, high].
    glm::vec3 colour(const std::string& what, float low, float high) {
        const float first = number(what, low, high);
        if (!nextIsNumber()) return glm::vec3(first);
        const float second = number(what, low, high);
        return {first, second, number(what + " (1 or 3 numbers)", low, high)};
    }

    /// A key may be given once per statement.
    void once(std::string_view key) {
        if (std::find(seen_.begin(), seen_.end(), key) != seen_.end()) fail("'" + std::string(key) + "' given twice");
        seen_.emplace_back(key);
    }
    bool has(std::string_view key) const { return std::find(seen_.begin(), seen_.end(), key) != seen_.end(); }

private:
    static std::optional<float> parseFloat(std::string_view token) {
        float value = 0.f;
        const char* end = token.data() + token.size();
        const auto [stop, error] = std::from_chars(token.data(), end, value);
        if (error != std::errc() || stop != end || !std::isfinite(value)) return std::nullopt;
        return value;
    }
    static std::string format(float value) {
        std::ostringstream out;
        out << value;
        return out.str();
    }

    std::vector<std::string_view> tokens_;
    std::string where_;
    std::size_t next_ = 1;  // after the keyword
    std::vector<std::string> seen_;  // keys given so far
};

std::vector<std::string_view> tokenize(std::string_view line) {
    line = line.substr(0, line.find('#'));  // a comment runs to the end of the line
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        std::size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) tokens.push_back(line.substr(i, j - i));
        i = j;
    }
    return tokens;
}

void parseCamera(Statement& s, CameraSpec& camera) {
    while (!s.done()) {
        const std::string key(s.word("a key (position, look_at, up, fov)"));
        s.once(key);
        if (key == "position") camera.position = s.vec3("position");
        else if (key == "look_at") camera.lookAt = s.vec3("look_at");
        else if (key == "up") camera.up = s.vec3("up");
        else if (key == "fov") camera.fovDegrees = s.number("fov (degrees)", 1.f, 179.f);
        else s.fail("unknown key '" + key + "' (expected position, look_at, up or fov)");
    }
    if (!s.has("position") || !s.has("look_at")) s.fail("needs 'position X Y Z' and 'look_at X Y Z'");
    const glm::vec3 forward = camera.lookAt - camera.position;
    if (glm::length(forward) == 0.f) s.fail("position and look_at are the same point");
    if (glm::length(glm::cross(forward, camera.up)) <= 1e-6f * glm::length(forward) * glm::length(camera.up))
        s.fail("up must not be zero nor parallel to the viewing direction");
}

PointLight parseLight(Statement& s) {
    PointLight light;
    while (!s.done()) {
        const std::string key(s.word("a key (position, intensity)"));
        s.once(key);
        if (key == "position") light.position = s.vec3("position");
        else if (key == "intensity") light.intensity = s.colour("intensity", 0.f, 1e6f);
        else s.fail("unknown key '" + key + "' (expected position or intensity)");
    }
    if (!s.has("position") || !s.has("intensity")) s.fail("needs 'position X Y Z' and 'intensity I' (or R G B)");
    return light;
}

Material parseMaterial(Statement& s) {
    Material m;
    m.name = std::string(s.word("a material name"));
    while (!s.done()) {
        const std::string key(s.word("a key (color, ambient, diffuse, specular, shininess, reflect)"));
        s.once(key);
        if (key == "color") m.color = s.colour("color", 0.f, 1.f);
        else if (key == "ambient") m.ambient = s.number("ambient", 0.f, 10.f);
        else if (key == "diffuse") m.diffuse = s.number("diffuse", 0.f, 10.f);
        else if (key == "specular") m.specular = s.number("specular", 0.f, 10.f);
        else if (key == "shininess") m.shininess = s.number("shininess", 0.f, 1e4f);
        else if (key == "reflect") m.reflect = s.number("reflect", 0.f, 1.f);
        else s.fail("unknown key '" + key + "' (expected color, ambient, diffuse, specular, shininess or reflect)");
    }
    return m;
}

SceneObject parseObject(Statement& s, const Scene& scene, const std::filesystem::path& baseDir) {
    SceneObject object;
    const std::string source(s.word("a generator (ball, torus, cone, icosphere, plane) or 'file PATH'"));
    if (source == "file") {
        object.mesh.kind = MeshSource::Kind::File;
        object.mesh.name = std::string(s.word("the mesh file's path"));
        object.mesh.path = baseDir / object.mesh.name;  // an absolute name replaces baseDir
    } else if (isGenerator(source)) {
        object.mesh.name = source;
    } else {
        s.fail("unknown mesh '" + source + "' (expected ball, torus, cone, icosphere, plane or 'file PATH')");
    }

    bool transformed = false;
    while (!s.done()) {
        const std::string key(s.word("a key (material, method, crease, normals, up, fit, scale, rotate, translate)"));
        if (key == "material") {
            s.once(key);
            const std::string name(s.word("a material name"));
            const auto it = std::find_if(scene.materials.begin(), scene.materials.end(),
                                         [&](const Material& m) { return m.name == name; });
            if (it == scene.materials.end())
                s.fail("unknown material '" + name + "' (define it on a 'material' line before the objects that use it)");
            object.material = static_cast<std::size_t>(it - scene.materials.begin());
        } else if (key == "method") {
            s.once(key);
            try {
                object.method = parseMethod(s.word("a method"));
            } catch (const std::invalid_argument& e) {
                s.fail(e.what());
            }
        } else if (key == "crease") {
            s.once(key);
            object.creaseDegrees = s.number("crease (degrees)", 0.f, 180.f);
        } else if (key == "normals") {
            s.once(key);
            const std::string which(s.word("computed or file"));
            const std::optional<bool> fileNormals = parseNormalsSource(which);
            if (!fileNormals) s.fail("normals: expected computed or file, got '" + which + "'");
            if (object.mesh.kind != MeshSource::Kind::File) s.fail("normals: only a mesh file has normals of its own");
            object.mesh.fileNormals = *fileNormals;
        } else if (key == "up") {
            s.once(key);
            const std::string axis(s.word("the mesh's up axis (y or z)"));
            const std::optional<UpAxis> up = parseUpAxis(axis);
            if (!up) s.fail("up: expected y or z, got '" + axis + "'");
            if (transformed || object.fit) s.fail("'up' must come before fit, scale, rotate and translate (it is applied first)");
            object.up = *up;
        } else if (key == "fit") {
            s.once(key);
            if (transformed) s.fail("'fit' must come before scale, rotate and translate (it is applied first)");
            object.fit = true;
        } else if (key == "scale") {
            const float sx = s.number("scale");
            glm::vec3 factor(sx);
            if (s.nextIsNumber()) factor = {sx, s.number("scale (1 or 3 numbers)"), s.number("scale (1 or 3 numbers)")};
            if (factor.x == 0.f || factor.y == 0.f || factor.z == 0.f) s.fail("scale must not be zero");
            object.transform = glm::scale(glm::mat4(1.f), factor) * object.transform;
            transformed = true;
        } else if (key == "rotate") {
            const std::string axis(s.word("an axis (x, y or z)"));
            if (axis != "x" && axis != "y" && axis != "z") s.fail("rotate: axis must be x, y or z, got '" + axis + "'");
            const glm::vec3 direction(axis == "x", axis == "y", axis == "z");
            const float degrees = s.number("rotate angle (degrees)");
            object.transform = glm::rotate(glm::mat4(1.f), glm::radians(degrees), direction) * object.transform;
            transformed = true;
        } else if (key == "translate") {
            object.transform = glm::translate(glm::mat4(1.f), s.vec3("translate")) * object.transform;
            transformed = true;
        } else {
            s.fail("unknown key '" + key + "' (expected material, method, crease, normals, up, fit, scale, rotate or translate)");
        }
    }
    return object;
}

}  // namespace

std::optional<UpAxis> parseUpAxis(std::string_view text) {
    if (text == "y") return UpAxis::Y;
    if (text == "z") return UpAxis::Z;
    return std::nullopt;
}

std::optional<bool> parseNormalsSource(std::string_view text) {
    if (text == "file") return true;
    if (text == "computed") return false;
    return std::nullopt;
}

std::string describe(const SceneObject& object) {
    return (object.line > 0 ? "object on line " + std::to_string(object.line) : std::string("object")) + " (" +
           object.mesh.name + ")";
}

Scene parseScene(std::string_view text, const std::string& sourceName, const std::filesystem::path& baseDir) {
    Scene scene;
    int cameraLine = 0;
    std::vector<std::string> userMaterials;  // names defined by the file ("default" may be redefined once)
    int lineNumber = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view line = text.substr(start, end - start);
        start = end + 1;
        ++lineNumber;
        std::vector<std::string_view> tokens = tokenize(line);
        if (tokens.empty()) continue;
        Statement s(std::move(tokens), sourceName + ":" + std::to_string(lineNumber));
        const std::string keyword(s.keyword());

        if (keyword == "camera") {
            if (cameraLine) s.fail("a second camera (the first is on line " + std::to_string(cameraLine) + ")");
            cameraLine = lineNumber;
            parseCamera(s, scene.camera);
        } else if (keyword == "light") {
            scene.lights.push_back(parseLight(s));
        } else if (keyword == "ambient") {
            scene.ambient = s.colour("ambient intensity", 0.f, 1e6f);
        } else if (keyword == "background") {
            scene.background = s.colour("background", 0.f, 1e6f);
        } else if (keyword == "bounces") {
            const float n = s.number("number of bounces", 0.f, 16.f);
            if (n != std::floor(n)) s.fail("number of bounces must be a whole number");
            scene.bounces = static_cast<int>(n);
        } else if (keyword == "material") {
            Material m = parseMaterial(s);
            if (std::find(userMaterials.begin(), userMaterials.end(), m.name) != userMaterials.end())
                s.fail("material '" + m.name + "' is defined twice");
            userMaterials.push_back(m.name);
            if (m.name == "default") scene.materials[0] = std::move(m);
            else scene.materials.push_back(std::move(m));
        } else if (keyword == "object") {
            SceneObject object = parseObject(s, scene, baseDir);
            object.line = lineNumber;
            scene.objects.push_back(std::move(object));
        } else {
            s.fail("unknown statement (expected camera, light, ambient, background, bounces, material or object)");
        }
        if (!s.done()) s.fail("unexpected text at the end of the line");
    }
    if (!cameraLine) throw SceneError(sourceName + ": no 'camera' line (every scene needs one)");
    if (scene.objects.empty()) throw SceneError(sourceName + ": no 'object' line (nothing to render)");
    return scene;
}

Scene loadSceneFile(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw SceneError(file.string() + ": cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError(file.string() + ": cannot read the scene file");
    return parseScene(text.str(), file.string(), file.parent_path());
}

}  // namespace bsn_render
