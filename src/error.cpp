#include <bsnormal/error.hpp>

namespace bsnormal {

Error::Error(const std::string& message) : std::runtime_error(message) {}

}  // namespace bsnormal
