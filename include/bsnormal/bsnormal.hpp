#pragma once
// bsnormal: smooth per-hit shading normals on coarse triangle meshes. The whole public API.

#include <bsnormal/error.hpp>
#include <bsnormal/mesh.hpp>
#include <bsnormal/mesh_view.hpp>
#include <bsnormal/normal_field.hpp>
#include <bsnormal/texture_derivatives.hpp>
#include <bsnormal/options.hpp>
#include <bsnormal/reflection.hpp>
#include <bsnormal/topology.hpp>
