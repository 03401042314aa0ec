#pragma once
// The analytic suite's surface families, each at two resolutions: what bsn-report measures every
// method on, and bsn-prototypes --analytic the prototypes on (one list, so that both see the same
// 12 x 2 meshes).

#include "surfaces.hpp"

#include <functional>
#include <string>
#include <vector>

namespace bsnormal::suite {

struct Family {
    std::string name;               // the surface, whatever its resolution
    std::function<Surface(int)> at;  // resolution level 0 (the paper's) or 1 (twice as fine)
    bool irregular = false;
};

inline std::vector<Family> analyticFamilies() {
    return {
        {"UV sphere", [](int l) { return uvSphere(32 << l, 16 << l); }},
        {"icosphere", [](int l) { return icosphere(1 + l); }},
        {"torus 48x12", [](int l) { return torus(48 << l, 12 << l); }},
        {"torus 24x8", [](int l) { return torus(24 << l, 8 << l); }},
        {"ellipsoid", [](int l) { return ellipsoid(32 << l, 16 << l); }},
        // Flatter than the first (smallest semi-axis 0.35 of the largest), as issue 10 asks: a
        // flatter triaxial one, an oblate disc and a needle-thin blade.
        {"ellipsoid 1:0.6:0.2", [](int l) { return ellipsoid(32 << l, 16 << l, {1.0, 0.6, 0.2}); }},
        {"ellipsoid 1:1:0.25", [](int l) { return ellipsoid(32 << l, 16 << l, {1.0, 1.0, 0.25}); }},
        {"ellipsoid 1:0.4:0.12", [](int l) { return ellipsoid(32 << l, 16 << l, {1.0, 0.4, 0.12}); }},
        {"cylinder", [](int l) { return cylinder(24 << l, 8 << l); }},
        {"cone", [](int l) { return cone(32 << l); }},
        {"jittered icosphere", [](int l) { return jitteredIcosphere(2 + l, 5); }, true},
        {"irregular torus", [](int l) { return irregularTorus(48 << l, 12 << l, 3); }, true},
    };
}

}  // namespace bsnormal::suite
