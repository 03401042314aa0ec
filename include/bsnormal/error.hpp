#pragma once
// bsnormal::Error: the one exception type the library throws.

#include <bsnormal/export.hpp>

#include <stdexcept>
#include <string>

namespace bsnormal {

/// Thrown by NormalField::build (and the mesh loader) for input that cannot be used.
/// what() names the culprit (vertex, triangle, file and line) and says what is wrong with it,
/// e.g. "bsnormal: position of vertex 17 is not finite (nan, 0, 1)".
class BSNORMAL_API Error : public std::runtime_error {
public:
    explicit Error(const std::string& message);
};

}  // namespace bsnormal
