// PLY 1.0, ASCII, binary_little_endian or binary_big_endian. The `vertex` element gives x, y, z
// and optionally nx, ny, nz; the `face` element a `vertex_indices` (or `vertex_index`) list of
// integers, polygons split as fans. Other properties and elements, lists included, are read past
// and ignored. ASCII records are one per line, so a short or long line is an error, not a shift.

#include "io/mesh_readers.hpp"
#include "io/text_scanner.hpp"
#include "common/vectors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace bsnormal::detail {
namespace {

enum class Type : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct TypeInfo {
    Type type;
    std::string_view name, alias;
    std::size_t size;
    double min, max;  // integer types only
};

constexpr TypeInfo kTypes[] = {
    {Type::Int8, "char", "int8", 1, -128.0, 127.0},
    {Type::UInt8, "uchar", "uint8", 1, 0.0, 255.0},
    {Type::Int16, "short", "int16", 2, -32768.0, 32767.0},
    {Type::UInt16, "ushort", "uint16", 2, 0.0, 65535.0},
    {Type::Int32, "int", "int32", 4, -2147483648.0, 2147483647.0},
    {Type::UInt32, "uint", "uint32", 4, 0.0, 4294967295.0},
    {Type::Float32, "float", "float32", 4, 0.0, 0.0},
    {Type::Float64, "double", "float64", 8, 0.0, 0.0},
};

const TypeInfo& info(Type type) { return kTypes[static_cast<int>(type)]; }
bool isInteger(Type type) { return type != Type::Float32 && type != Type::Float64; }

std::optional<Type> typeNamed(std::string_view name) {
    for (const TypeInfo& t : kTypes)
        if (name == t.name || name == t.alias) return t.type;
    return std::nullopt;
}

struct Property {
    std::string name;
    Type type = Type::Float32;      // of the value, or of a list's items
    std::optional<Type> countType;  // set for a list
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
    std::size_t line = 0;  // of its header line
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

struct Header {
    Encoding encoding = Encoding::Ascii;
    std::vector<Element> elements;
};

// Where the values the mesh needs are: element and property indices.
struct Layout {
    const Element* vertex = nullptr;
    const Element* face = nullptr;
    int position[3] = {-1, -1, -1};
    int normal[3] = {-1, -1, -1};
    int indices = -1;
};

Header readHeader(TextLines& lines) {
    if (!lines.next() || lines.line() != "ply") failFile(lines.name(), "not a PLY file: it does not start with 'ply'");
    Header header;
    bool haveFormat = false;
    while (true) {
        if (!lines.next()) failFile(lines.name(), "truncated PLY header: no end_header line");
        Tokens tokens(lines.line());
        std::string_view keyword, word;
        if (!tokens.next(keyword)) lines.fail("blank line in the PLY header");
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            std::string_view version;
            if (haveFormat) lines.fail("second format line");
            if (!tokens.next(word) || !tokens.next(version) || !tokens.atEnd())
                lines.fail("bad format line (format <ascii|binary_little_endian|binary_big_endian> 1.0 expected)");
            if (word == "ascii")
                header.encoding = Encoding::Ascii;
            else if (word == "binary_little_endian")
                header.encoding = Encoding::LittleEndian;
            else if (word == "binary_big_endian")
                header.encoding = Encoding::BigEndian;
            else
                lines.fail("unsupported PLY format " + quote(word));
            if (version != "1.0") lines.fail("unsupported PLY version " + quote(version) + " (1.0 expected)");
            haveFormat = true;
            continue;
        }
        if (!haveFormat) lines.fail("the PLY header has no format line before " + quote(keyword));
        if (keyword == "end_header") {
            if (!tokens.atEnd()) lines.fail("unexpected " + quote(tokens.rest()) + " after end_header");
            return header;
        }
        if (keyword == "element") {
            std::string_view name, count;
            if (!tokens.next(name) || !tokens.next(count) || !tokens.atEnd())
                lines.fail("bad element line (element <name> <count> expected)");
            const std::int64_t n = lines.toInteger(count, "element count");
            if (n < 0) lines.fail("negative element count " + quote(count));
            for (const Element& e : header.elements)
                if (e.name == name) lines.fail("second element named " + quote(name));
            header.elements.push_back({std::string(name), std::uint64_t(n), {}, lines.number()});
            continue;
        }
        if (keyword == "property") {
            if (header.elements.empty()) lines.fail("property before any element");
            Property property;
            std::string_view type, name;
            if (!tokens.next(type)) lines.fail("bad property line (property <type> <name> expected)");
            if (type == "list") {
                std::string_view countType;
                if (!tokens.next(countType) || !tokens.next(type))
                    lines.fail("bad list property (property list <count type> <item type> <name> expected)");
                property.countType = typeNamed(countType);
                if (!property.countType) lines.fail("unknown PLY type " + quote(countType));
                if (!isInteger(*property.countType))
                    lines.fail("list count type " + quote(countType) + " is not an integer type");
            }
            const std::optional<Type> t = typeNamed(type);
            if (!t) lines.fail("unknown PLY type " + quote(type));
            property.type = *t;
            if (!tokens.next(name) || !tokens.atEnd())
                lines.fail("bad property line (property <type> <name> expected)");
            Element& element = header.elements.back();
            for (const Property& p : element.properties)
                if (p.name == name)
                    lines.fail("second property named " + quote(name) + " in element " + quote(element.name));
            property.name = name;
            element.properties.push_back(std::move(property));
            continue;
        }
        lines.fail("unknown PLY header line " + quote(keyword));
    }
}

int propertyIndex(const Element& element, std::string_view name) {
    for (std::size_t i = 0; i < element.properties.size(); ++i)
        if (element.properties[i].name == name) return int(i);
    return -1;
}

Layout findLayout(const Header& header, const std::string& file) {
    Layout layout;
    for (const Element& e : header.elements) {
        if (e.count > 0 && e.properties.empty())
            failLine(file, e.line, "element " + quote(e.name) + " has records but no properties");
        if (e.name == "tristrips") failLine(file, e.line, "triangle strips ('tristrips') are not supported");
        if (e.name == "vertex") layout.vertex = &e;
        if (e.name == "face") layout.face = &e;
    }
    if (layout.vertex) {
        const Element& v = *layout.vertex;
        if (v.count > kMaxElements) failLine(file, v.line, "more than 4294967295 vertices");
        const char* names[] = {"x", "y", "z", "nx", "ny", "nz"};
        for (int a = 0; a < 3; ++a) {
            layout.position[a] = propertyIndex(v, names[a]);
            layout.normal[a] = propertyIndex(v, names[3 + a]);
            if (layout.position[a] < 0) failLine(file, v.line, std::string("vertex has no property ") + names[a]);
        }
        const int normals = (layout.normal[0] >= 0) + (layout.normal[1] >= 0) + (layout.normal[2] >= 0);
        if (normals != 0 && normals != 3) failLine(file, v.line, "vertex has some of nx, ny, nz but not all three");
        for (const int p : {layout.position[0], layout.position[1], layout.position[2], layout.normal[0],
                            layout.normal[1], layout.normal[2]})
            if (p >= 0 && v.properties[p].countType)
                failLine(file, v.line, "vertex property " + quote(v.properties[p].name) + " is a list");
    }
    if (layout.face) {
        const Element& f = *layout.face;
        const int indices = propertyIndex(f, "vertex_indices"), index = propertyIndex(f, "vertex_index");
        if (indices >= 0 && index >= 0) failLine(file, f.line, "face has both vertex_indices and vertex_index");
        layout.indices = indices >= 0 ? indices : index;
        if (layout.indices < 0) failLine(file, f.line, "face has no vertex_indices list");
        const Property& p = f.properties[layout.indices];
        if (!p.countType || !isInteger(p.type))
            failLine(file, f.line, "face property " + quote(p.name) + " is not a list of integers");
    }
    return layout;
}

// The fewest bytes a valid record of `element` takes ("0 " for an ASCII value; a face's index
// list has 3 indices at least). The counts are the header's claim: what is reserved for them is
// capped by what the file's bytes can hold, and a false claim ends in "truncated".
std::uint64_t minimumRecordBytes(const Element& element, const Layout& layout, Encoding encoding) {
    std::uint64_t bytes = 0;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        const std::uint64_t items = &element == layout.face && int(k) == layout.indices ? 3 : 0;
        if (encoding == Encoding::Ascii)
            bytes += 2 * (1 + items);
        else
            bytes += p.countType ? info(*p.countType).size + items * info(p.type).size : info(p.type).size;
    }
    return bytes;
}

std::size_t reservable(const Element& element, const Layout& layout, Encoding encoding, std::size_t available) {
    return std::size_t(
        std::min<std::uint64_t>(element.count, (available + 1) / minimumRecordBytes(element, layout, encoding)));
}

// Values of a binary body, bounds-checked. Messages give the byte offset of the value.
class BinarySource {
public:
    BinarySource(std::string_view bytes, std::size_t offset, Encoding encoding, const std::string& name)
        : bytes_(bytes), pos_(offset), bigEndian_(encoding == Encoding::BigEndian), name_(name) {}

    void beginRecord(const Element& element, std::uint64_t index) {
        element_ = &element;
        index_ = index;
        recordAt_ = pos_;
    }
    void endRecord() {}

    double scalar(Type type, std::string_view /*property*/) {
        const std::size_t size = info(type).size;
        valueAt_ = pos_;
        if (bytes_.size() - pos_ < size)
            fail("truncated: the file ends inside " + element_->name + " " + std::to_string(index_));
        // Assembled byte by byte in the file's order: the same on any host.
        std::uint64_t raw = 0;
        for (std::size_t i = 0; i < size; ++i) {
            const std::uint64_t byte = static_cast<unsigned char>(bytes_[pos_ + (bigEndian_ ? i : size - 1 - i)]);
            raw = raw << 8 | byte;
        }
        pos_ += size;
        switch (type) {
        case Type::Int8:
            return std::int8_t(raw);
        case Type::UInt8:
            return std::uint8_t(raw);
        case Type::Int16:
            return std::int16_t(raw);
        case Type::UInt16:
            return std::uint16_t(raw);
        case Type::Int32:
            return std::int32_t(raw);
        case Type::UInt32:
            return std::uint32_t(raw);
        case Type::Float32:
            return std::bit_cast<float>(std::uint32_t(raw));
        case Type::Float64:
            return std::bit_cast<double>(raw);
        }
        return 0.0;
    }
    void skip(Type type, std::uint64_t count) {
        const std::size_t size = info(type).size;
        valueAt_ = pos_;
        if ((bytes_.size() - pos_) / size < count)
            fail("truncated: the file ends inside " + element_->name + " " + std::to_string(index_));
        pos_ += count * size;
    }
    void finish() {
        if (pos_ != bytes_.size())
            failByte(name_, pos_, std::to_string(bytes_.size() - pos_) + " bytes after the last element");
    }
    /// Fails at the value just read, or at the start of the record.
    [[noreturn]] void fail(const std::string& what) const { failByte(name_, valueAt_, what); }
    [[noreturn]] void failRecord(const std::string& what) const { failByte(name_, recordAt_, what); }

private:
    std::string_view bytes_;
    std::size_t pos_, valueAt_ = 0, recordAt_ = 0;
    bool bigEndian_;
    const std::string& name_;
    const Element* element_ = nullptr;
    std::uint64_t index_ = 0;
};

// Values of an ASCII body: one record per line (blank lines are skipped).
class AsciiSource {
public:
    explicit AsciiSource(TextLines& lines) : lines_(lines) {}

    void beginRecord(const Element& element, std::uint64_t index) {
        element_ = &element;
        index_ = index;
        do {
            if (!lines_.next())
                failFile(lines_.name(), "truncated: the file ends before " + record() + " (the header says " +
                                            std::to_string(element.count) + ")");
            tokens_ = Tokens(lines_.line());
        } while (tokens_.atEnd());
    }
    void endRecord() {
        if (!tokens_.atEnd()) lines_.fail("extra value " + quote(tokens_.rest()) + " on the line of " + record());
    }

    double scalar(Type type, std::string_view property) {
        std::string_view token;
        const auto what = [&] { return "property " + std::string(property) + " of " + record(); };
        if (!tokens_.next(token)) lines_.fail("truncated line: " + what() + " is missing");
        if (type == Type::Float32) return lines_.toFloat(token, what);
        if (type == Type::Float64) return lines_.toDouble(token, what);
        const std::int64_t value = lines_.toInteger(token, what);
        if (double(value) < info(type).min || double(value) > info(type).max)
            lines_.fail("number " + quote(token) + " in " + what() + " is out of range for " +
                        std::string(info(type).name));
        return double(value);
    }
    void skip(Type type, std::uint64_t count) {
        for (std::uint64_t i = 0; i < count; ++i) scalar(type, "list item");
    }
    void finish() {
        while (lines_.next())
            if (!Tokens(lines_.line()).atEnd()) lines_.fail("unexpected data after the last element");
    }
    [[noreturn]] void fail(const std::string& what) const { lines_.fail(what); }
    [[noreturn]] void failRecord(const std::string& what) const { lines_.fail(what); }

private:
    std::string record() const { return element_->name + " " + std::to_string(index_); }

    TextLines& lines_;
    Tokens tokens_{""};
    const Element* element_ = nullptr;
    std::uint64_t index_ = 0;
};

template <class Source>
float coordinate(Source& source, double value, const char* what, std::uint64_t vertex) {
    if (!std::isfinite(value))
        source.fail(std::string(what) + " of vertex " + std::to_string(vertex) + " is not finite (" +
                    formatNumber(value) + ")");
    if (std::abs(value) > double(std::numeric_limits<float>::max()))
        source.fail(std::string(what) + " of vertex " + std::to_string(vertex) + " is out of float range (" +
                    formatNumber(value) + ")");
    return static_cast<float>(value);
}

template <class Source>
void readPolygon(Source& source, const Property& p, std::uint64_t face, std::uint64_t vertexCount, Mesh& mesh) {
    const double n = source.scalar(*p.countType, p.name);
    if (n < 3)
        source.fail("face " + std::to_string(face) + " has " + std::to_string(std::int64_t(n)) +
                    " vertices, at least 3 needed");
    PolygonFan fan;
    for (std::uint64_t k = 0; k < std::uint64_t(n); ++k) {
        const double index = source.scalar(p.type, p.name);
        if (index < 0 || index >= double(vertexCount))
            source.fail("face " + std::to_string(face) + " refers to vertex " + std::to_string(std::int64_t(index)) +
                        ", but the file has " + std::to_string(vertexCount) + " vertices");
        if (!fan.add(static_cast<std::uint32_t>(index), mesh.triangles)) source.fail("more than 4294967295 triangles");
    }
}

template <class Source>
Mesh readBody(const Header& header, const Layout& layout, std::size_t available, Source& source) {
    Mesh mesh;
    const std::uint64_t vertexCount = layout.vertex ? layout.vertex->count : 0;
    const bool hasNormals = layout.normal[0] >= 0;
    // Where each vertex property goes: 0-2 the position, 3-5 the normal, -1 nowhere.
    std::vector<int> slot;
    if (layout.vertex) {
        slot.assign(layout.vertex->properties.size(), -1);
        for (int a = 0; a < 3; ++a) {
            slot[layout.position[a]] = a;
            if (hasNormals) slot[layout.normal[a]] = 3 + a;
        }
        mesh.positions.reserve(reservable(*layout.vertex, layout, header.encoding, available));
        if (hasNormals) mesh.normals.reserve(mesh.positions.capacity());
    }
    if (layout.face) mesh.triangles.reserve(reservable(*layout.face, layout, header.encoding, available));

    for (const Element& element : header.elements) {
        const bool isVertex = &element == layout.vertex, isFace = &element == layout.face;
        for (std::uint64_t i = 0; i < element.count; ++i) {
            source.beginRecord(element, i);
            float vertex[6] = {};
            for (std::size_t k = 0; k < element.properties.size(); ++k) {
                const Property& p = element.properties[k];
                if (isFace && int(k) == layout.indices) {
                    readPolygon(source, p, i, vertexCount, mesh);
                } else if (p.countType) {
                    const double n = source.scalar(*p.countType, p.name);
                    if (n < 0) source.fail("negative list length in " + element.name + " " + std::to_string(i));
                    source.skip(p.type, std::uint64_t(n));
                } else {
                    const double value = source.scalar(p.type, p.name);
                    if (isVertex && slot[k] >= 0)
                        vertex[slot[k]] = coordinate(source, value, slot[k] < 3 ? "position" : "normal", i);
                }
            }
            source.endRecord();
            if (!isVertex) continue;
            mesh.positions.push_back({vertex[0], vertex[1], vertex[2]});
            if (hasNormals) {
                const glm::vec3 normal(vertex[3], vertex[4], vertex[5]);
                if (hasZeroLength(normal)) source.failRecord("normal of vertex " + std::to_string(i) + " has zero length");
                mesh.normals.push_back(normal);
            }
        }
    }
    source.finish();
    return mesh;
}

}  // namespace

Mesh readPly(std::string_view bytes, const std::string& name) {
    TextLines lines(bytes, name);
    const Header header = readHeader(lines);
    const Layout layout = findLayout(header, name);
    const std::size_t available = bytes.size() - lines.offset();
    if (header.encoding == Encoding::Ascii) {
        AsciiSource source(lines);
        return readBody(header, layout, available, source);
    }
    BinarySource source(bytes, lines.offset(), header.encoding, name);
    return readBody(header, layout, available, source);
}

}  // namespace bsnormal::detail
