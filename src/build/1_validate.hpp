#pragma once
// Step 1 of a build: reject what cannot be used, naming the culprit.

#include <bsnormal/mesh_view.hpp>
#include <bsnormal/options.hpp>

namespace bsnormal::detail {

/// Throws Error for the bad inputs listed at NormalField::build; returns normally otherwise.
void validate(const MeshView& mesh, const Options& options);

}  // namespace bsnormal::detail
