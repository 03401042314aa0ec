#pragma once
// A build, start to end: the steps of src/build/ in the order their file names give.

#include "eval/records.hpp"

#include <bsnormal/mesh_view.hpp>
#include <bsnormal/options.hpp>

#include <memory>

namespace bsnormal::detail {

/// Everything NormalField::build does but wrap the result: validate (throws Error), topology,
/// face geometry, fans, vertex normals, edge details (BSpline) or cubic controls (Cubic), face
/// records.
std::unique_ptr<FieldStorage> buildFieldStorage(const MeshView& mesh, const Options& options);

}  // namespace bsnormal::detail
