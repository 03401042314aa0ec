#pragma once
// Real assets (data/realasset/README.md, docs/evaluation.md section 4): coarse meshes decimated
// from dense ones, measured against the dense mesh. The truth for a point of a coarse face is the
// closest point of the dense mesh, and there the linear blend of the dense mesh's angle-weighted
// vertex normals (split at dense edges sharper than the crease angle: 40 degrees on fandisk).

#include "closest_point.hpp"
#include "metrics.hpp"

#include <bsnormal/mesh.hpp>
#include <bsnormal/normal_field.hpp>

#include <glm/vec3.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace bsnormal::suite {

/// The frame the coarse assets were made in: p -> (p - centre) * scale, with centre the dense
/// mesh's bounding-box centre and scale 1 / the box's diagonal (computed in double).
struct Frame {
    glm::dvec3 centre{0.0};
    double scale = 1.0;
    glm::dvec3 apply(const glm::dvec3& p) const { return (p - centre) * scale; }
};
Frame unitDiagonalFrame(const Mesh& mesh);

/// The truth at a point: the closest point of the dense mesh and the interpolated normal there.
struct DenseTruth {
    glm::dvec3 normal;   ///< unit
    glm::dvec3 closest;  ///< the closest point of the dense mesh
    std::uint32_t denseFace;
    double distance;     ///< from the query point to `closest`
};

/// A dense mesh in the coarse assets' frame, ready to answer truth queries.
class DenseReference {
public:
    /// Reads `path` with bsnormal::loadMesh (weldDistance 0, its normals ignored), moves it into
    /// unitDiagonalFrame, and computes its angle-weighted vertex normals split at edges sharper
    /// than `creaseDegrees` (NormalField::build with Method::Phong, read by vertexNormal).
    DenseReference(const std::filesystem::path& path, float creaseDegrees);
    /// The same for a mesh already read (its normals are ignored).
    DenseReference(Mesh original, float creaseDegrees);

    DenseTruth truth(const glm::dvec3& p) const;
    /// Distance from p to the nearest crease (a shared dense edge whose face normals are more than
    /// the crease angle apart); infinity when the mesh has none at this crease angle.
    double creaseDistance(const glm::dvec3& p) const;
    /// Distance from p to the nearest dense vertex.
    double vertexDistance(const glm::dvec3& p, std::uint32_t* vertex = nullptr) const;
    /// The dense vertex normal the truth interpolates at corner k of dense face f.
    glm::dvec3 cornerNormal(std::uint32_t f, int k) const { return cornerNormals_[3 * f + k]; }

    const Frame& frame() const { return frame_; }
    const Mesh& mesh() const { return mesh_; }  ///< float positions in the frame, no normals
    std::size_t creaseCount() const { return creases_.size(); }

private:
    Frame frame_;
    Mesh mesh_;
    std::vector<glm::dvec3> cornerNormals_;
    TriangleTree tree_;
    std::vector<std::pair<glm::dvec3, glm::dvec3>> creases_;
    BoxTree creaseTree_, vertexTree_;
};

/// Largest distance from a coarse vertex to the nearest dense vertex: the coarse vertices are
/// dense vertices, so this is float rounding when both are in the same frame.
double frameResidual(const Mesh& coarse, const DenseReference& dense);

/// How a hit is reported (data/realasset/README.md): clean, or apart.
struct HitKinds {
    bool farSide = false;     ///< the truth is more than 90 degrees from the coarse face's normal
    bool nearCrease = false;  ///< within `nearCreaseDistance` of a dense crease (fandisk)
    bool clean() const { return !farSide && !nearCrease; }
};

/// The hits on one coarse mesh and their method-independent truth.
struct RealSample {
    std::vector<SurfaceHit> hits;
    std::vector<glm::dvec3> truths;
    std::vector<HitKinds> kinds;
    std::size_t farSide = 0, nearCrease = 0, clean = 0;
};

constexpr double kNearCreaseDistance = 0.001;  // of the unit diagonal

/// `count` area-uniform hits on `coarse` (suite::sampleHits, `seed`) with their truths and kinds.
RealSample sampleRealAsset(const Mesh& coarse, const DenseReference& dense, std::size_t count, std::uint64_t seed);

/// One field's figures on one coarse mesh (the columns of bsn-realasset's CSV).
struct RealFigures {
    double mean = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;  ///< degrees, clean hits
    double kink = 0.0;                                  ///< docs/evaluation.md 2.5, edges smooth at the crease angle
    double kinkJoined = 0.0;  ///< the same over those of them the field joins (no fold-detached corner's)
    double kinkFine = 0.0;    ///< kink with a quarter of its difference step (docs/evaluation.md 2.5, "The step")
    double c0Joined = 0.0;      ///< largest C0 gap (degrees) over the edges the field joins
    double unjoinedShare = 0.0; ///< share of consistent manifold edges the field does not join
    std::vector<std::pair<std::uint32_t, double>> worstFaces;  ///< (face, mean clean error), worst first
    double nsPerHit = 0.0;
};

/// Measures `field`, built on `mesh`, on `sample` (whose hits were drawn on a mesh with the same
/// faces and corner positions). `rounds` timing rounds (0: no timing); `worst` faces reported,
/// among faces with at least 5 clean hits.
RealFigures measureRealField(const Mesh& mesh, const NormalField& field, const RealSample& sample, float creaseDegrees,
                             int rounds, int worst = 3);

/// The truth's own kink on `mesh`'s smooth edges at the crease angle.
double realTruthKink(const Mesh& mesh, const DenseReference& dense, float creaseDegrees);

/// The coarse assets of data/realasset/README.md (and the held-out ones of data/holdout/README.md):
/// name, sizes (triangles), crease angle, and where the files are.
struct RealAssetFamily {
    std::string name;  ///< "armadillo": data/meshes/armadillo.obj, data/realasset/armadillo_F[_baked].obj
    std::vector<int> sizes;
    float creaseDegrees;
    std::string source = {};         ///< the dense mesh, data/meshes/SOURCE.obj; empty: `name`
    std::string folder = "realasset";  ///< the coarse files' folder under data/

    std::string sourceName() const { return source.empty() ? name : source; }

    /// The coarse mesh's name, "armadillo_500": its files are NAME.obj and NAME_baked.obj.
    std::string meshName(int size) const { return name + "_" + std::to_string(size); }
    /// Whether a command line's `--only` (empty: everything; a family, "spot"; or a mesh,
    /// "spot_500") asks for this family's mesh of `size`, or, without a size, for any of them.
    bool selected(const std::string& only, int size) const {
        return only.empty() || only == name || only == meshName(size);
    }
    bool selected(const std::string& only) const {
        for (int size : sizes)
            if (selected(only, size)) return true;
        return false;
    }
};
std::vector<RealAssetFamily> realAssetFamilies();
/// The held-out coarse meshes of data/holdout/README.md: made like the real assets (or, bunny_lowres,
/// by another pipeline) from meshes that no method's constants were tuned on.
std::vector<RealAssetFamily> heldOutFamilies();

/// A coarse asset: positions only, and the baked file (same faces, same corner positions, its own
/// vertex numbering and normals). Throws std::runtime_error when the two files disagree.
struct CoarseAsset {
    Mesh computed, baked;
};
CoarseAsset loadCoarseAsset(const std::filesystem::path& realAssetDir, const std::string& name, int size);

}  // namespace bsnormal::suite
