#pragma once
// Lines, tokens and numbers of the text mesh formats (OBJ, OFF, ASCII PLY and STL), strictly:
// a number is the whole token, finite and in range, and every failure names file and line.

#include "io/mesh_readers.hpp"

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

namespace bsnormal::detail {

enum class NumberError { None, Syntax, NotFinite, OutOfRange };

/// std::from_chars over the whole token, after an optional leading '+' (which it does not take;
/// a second sign after the '+' must still fail): Syntax unless the token is one number,
/// OutOfRange beyond T's range.
template <class T>
NumberError parseWholeToken(std::string_view token, T& value) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
    const char* end = token.data() + token.size();
    auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (ec == std::errc::invalid_argument || ptr != end) return NumberError::Syntax;
    if (ec == std::errc::result_out_of_range) return NumberError::OutOfRange;
    return NumberError::None;
}

/// Parses a whole token as a float: decimal or scientific, an optional leading '+'. NaN and
/// infinity are NotFinite. A value beyond float's range is OutOfRange; one below the smallest
/// float rounds to a denormal or zero (it is a valid number that float cannot resolve).
inline NumberError parseFloat(std::string_view token, float& value) {
    const NumberError e = parseWholeToken(token, value);
    if (e == NumberError::OutOfRange) {
        // Either too large for float or too small: double tells which.
        double wide = 0.0;
        if (parseWholeToken(token, wide) != NumberError::None || std::abs(wide) > double(std::numeric_limits<float>::max()))
            return NumberError::OutOfRange;
        value = static_cast<float>(wide);
    } else if (e != NumberError::None) {
        return e;
    }
    return std::isfinite(value) ? NumberError::None : NumberError::NotFinite;
}

/// As parseFloat, for double.
inline NumberError parseDouble(std::string_view token, double& value) {
    const NumberError e = parseWholeToken(token, value);
    if (e != NumberError::None) return e;
    return std::isfinite(value) ? NumberError::None : NumberError::NotFinite;
}

/// Parses a whole token as a decimal integer with an optional sign.
inline NumberError parseInteger(std::string_view token, std::int64_t& value) { return parseWholeToken(token, value); }

/// "bad number 'abc' in vertex" and the like; `what` names the record.
inline std::string describe(NumberError error, std::string_view token, std::string_view what) {
    switch (error) {
    case NumberError::Syntax:
        return "bad number " + quote(token) + " in " + std::string(what);
    case NumberError::NotFinite:
        return quote(token) + " in " + std::string(what) + " is not a finite number";
    case NumberError::OutOfRange:
        return "number " + quote(token) + " in " + std::string(what) + " is out of range";
    case NumberError::None:
        break;
    }
    return {};
}

/// The whitespace-separated tokens of one line.
class Tokens {
public:
    explicit Tokens(std::string_view line) : rest_(line) {}

    /// The next token, or false when the line has no more.
    bool next(std::string_view& token) {
        skipBlanks();
        if (rest_.empty()) return false;
        std::size_t n = 0;
        while (n < rest_.size() && rest_[n] != ' ' && rest_[n] != '\t') ++n;
        token = rest_.substr(0, n);
        rest_.remove_prefix(n);
        return true;
    }
    bool atEnd() {
        skipBlanks();
        return rest_.empty();
    }
    /// The unread rest of the line, from its next token on.
    std::string_view rest() {
        skipBlanks();
        return rest_;
    }

private:
    void skipBlanks() {
        while (!rest_.empty() && (rest_[0] == ' ' || rest_[0] == '\t')) rest_.remove_prefix(1);
    }
    std::string_view rest_;
};

/// Splits a text into lines, counting them for messages. Lines end at LF or CRLF. Any other
/// control byte but tab (NUL, a lone CR, ...) is an error: the file is binary, or not the text
/// it claims to be.
class TextLines {
public:
    TextLines(std::string_view text, const std::string& name) : text_(text), name_(name) {}

    /// Moves to the next line; false after the last one.
    bool next() {
        if (pos_ >= text_.size()) return false;
        ++number_;
        const std::size_t begin = pos_;
        const std::size_t newline = text_.find('\n', begin);
        std::size_t end = newline == std::string_view::npos ? text_.size() : newline;
        pos_ = newline == std::string_view::npos ? end : end + 1;
        if (end > begin && text_[end - 1] == '\r') --end;
        line_ = text_.substr(begin, end - begin);
        // One branch-free pass (the compiler vectorizes it); the culprit is looked up only then.
        std::size_t bad = 0;
        for (const char ch : line_) {
            const auto c = static_cast<unsigned char>(ch);
            bad += ((c < 0x20) & (c != '\t')) | (c == 0x7f);
        }
        if (bad != 0)
            for (const char ch : line_)
                if (const auto c = static_cast<unsigned char>(ch); (c < 0x20 && c != '\t') || c == 0x7f)
                    fail("unexpected byte " + hexByte(c) + " in a text file (binary data?)");
        return true;
    }

    std::string_view line() const { return line_; }
    std::size_t number() const { return number_; }
    /// Byte offset of the first byte after the current line.
    std::size_t offset() const { return pos_; }
    const std::string& name() const { return name_; }

    [[noreturn]] void fail(const std::string& what) const { failLine(name_, number_, what); }

    /// The token as a number, or a failure naming `what` the number is in: a string, or a
    /// function that makes one, so that a message costs nothing until it is needed.
    template <class What>
    float toFloat(std::string_view token, const What& what) const {
        return toNumber<float>(parseFloat, token, what);
    }
    template <class What>
    double toDouble(std::string_view token, const What& what) const {
        return toNumber<double>(parseDouble, token, what);
    }
    template <class What>
    std::int64_t toInteger(std::string_view token, const What& what) const {
        return toNumber<std::int64_t>(parseInteger, token, what);
    }

private:
    template <class T, class What>
    T toNumber(NumberError (*parse)(std::string_view, T&), std::string_view token, const What& what) const {
        T value{};
        if (const NumberError e = parse(token, value); e != NumberError::None) fail(describe(e, token, text(what)));
        return value;
    }
    static std::string text(std::string_view what) { return std::string(what); }
    template <class F>
    requires std::invocable<const F&>
    static std::string text(const F& what) { return what(); }

    std::string_view text_;
    const std::string& name_;
    std::size_t pos_ = 0;
    std::size_t number_ = 0;
    std::string_view line_;
};

}  // namespace bsnormal::detail
