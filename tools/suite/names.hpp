#pragma once
// How the tools spell a method on a command line and in a CSV: bsnormal::toString in lower case
// ("flat", "phong", "bspline", "pn").

#include <bsnormal/options.hpp>

#include <string>

namespace bsnormal::suite {

inline std::string lowerName(Method method) {
    std::string name(toString(method));
    for (char& c : name)
        if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
    return name;
}

}  // namespace bsnormal::suite
