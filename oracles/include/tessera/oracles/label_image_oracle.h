// SPDX-License-Identifier: MIT
#pragma once
/// \file
/// Oracle of a labeled 3D image (CGAL's Labeled_mesh_domain_3 over a segmented image). Two label
/// functions: Trilinear (the default, CGAL's; described last) and Nearest, described first.
/// Voxel (i, j, k) is the box of size `spacing` centred at origin + (i sx, j sy, k sz); with
/// Nearest, label(p) is the label of the voxel containing p (half-open:
/// a point on a face between two voxels gets the voxel with the larger index), 0 outside the
/// image. The boundary is the union of the voxel faces across which the label changes (and the
/// image border faces of nonzero voxels); the patch of an interface between labels a and b is
/// pair_patch_id(a, b).
///
/// intersect(a, b) walks the voxels the segment passes through, in order (3D DDA, Amanatides &
/// Woo 1987), and returns the first voxel face where the label changes. This is the limit of a
/// bisection on labels made exact: the point lies on the face (up to the rounding of one
/// division, far below accuracy()), and no crossing is missed, however thin the structures:
/// label changes inside a voxel do not exist for this label function. When the segment passes
/// exactly through a voxel edge or corner, all tied axes are stepped at once.
///
/// initial_points(n): every 6-connected component of every label (label-0 cavities included;
/// the label-0 region connected to the image border, the outside, excluded) gets one point: the
/// centre of the lower-z face of its first voxel in x-fastest order. No voxel of the component
/// lies below that face, so the face is on the component's outer boundary, and the point is
/// exactly on the domain boundary. It gets min_points_per_component - 1 more points by
/// farthest-point sampling over up to 256 boundary faces spread over the component (the two
/// x-faces of every k-th run; a lone seed may have no restricted facet around it). Then
/// farthest-point sampling over (at most 20000 sampled) boundary face centres adds points up to
/// n. The components come from run-based labeling (LabelComponents); memory: 16 bytes per run.
///
/// With LabelInterpolation::Trilinear (CGAL's labellized trilinear interpolation, the label
/// function of Labeled_mesh_domain_3::create_labeled_image_mesh_domain): label(p) is the label
/// with the largest total trilinear weight among the 8 voxel centres around p (voxels outside the
/// image count as label 0; ties go to the smaller label). Its boundary is no longer made of voxel
/// faces: it cuts the voxel corners and edges, so a facet-distance bound below the voxel size no
/// longer chases staircase steps. intersect() then samples the segment every half voxel (clipped
/// to bbox()) and bisects each label change to accuracy(): a bipolar segment always gets a
/// crossing with label_before == label(a); structures thinner than half a voxel along the
/// segment can be missed between samples. Initial points are the same face centres, each moved
/// by bisection between the two voxel centres of its face onto the interpolated boundary.
/// Trilinear is the default: the nearest function's staircase is a boundary no segmented organ
/// has, and a facet distance below the voxel size refines its steps (3-label 100^3 image at
/// s = 4 voxels: 5x the vertices of Trilinear and of CGAL). Nearest is the choice when no
/// structure thinner than a voxel may be missed and crossings must lie exactly on voxel faces.

#include <cstdint>
#include <vector>

#include "tessera/common/mesh_data.h"
#include "tessera/oracles/oracle.h"

namespace tessera::oracles {

/// The label function of LabelImageOracle (see the file comment).
enum class LabelInterpolation {
  Nearest,    ///< the label of the voxel containing p (boundary = voxel faces); exact walk
  Trilinear,  ///< the label of largest trilinear weight among the 8 nearest voxel centres
};

/// Options of LabelImageOracle.
struct LabelImageOptions {
  LabelInterpolation interpolation = LabelInterpolation::Trilinear;  ///< label function
  double relative_accuracy = 1e-6;   ///< the accuracy() reported (the points are much better)
  int min_points_per_component = 4;  ///< initial_points(): at least this many per component
                                     ///< when it has that many boundary faces
};

/// Labeled-image oracle (see the file comment).
class LabelImageOracle final : public Oracle {
 public:
  /// Takes the image (moved or copied). Throws InvalidInput for empty or inconsistent sizes,
  /// spacing <= 0, non-finite origin, a negative label, a label > 46340 (patch ids), and
  /// "nothing to mesh: image has no nonzero label".
  explicit LabelImageOracle(LabelImage image, const LabelImageOptions& options = {});
  /// Most voxels along one axis (also refused beyond it): the voxel coordinates u of the
  /// trilinear label stay in (-1, 2^21), where truncation to 32-bit integers is exact.
  static constexpr std::size_t kMaxVoxelsPerAxis = (std::size_t(1) << 21) - 1;

  Box3 bbox() const override { return box_; }
  Sphere3 bounding_sphere() const override { return sphere_; }
  double accuracy() const override { return options_.relative_accuracy * sphere_.radius; }
  /// See the file comment. `component` numbers the label components (not boundary components:
  /// two label components may share one connected boundary).
  std::vector<InitialPoint> initial_points(std::size_t n_hint) const override;
  int label(const Point3& p) const override;
  std::optional<Intersection> intersect(const Point3& a, const Point3& b) const override;
  /// Every label change along the walk, in order.
  std::size_t intersect_all(const Point3& a, const Point3& b, Intersection* out,
                            std::size_t capacity) const override;

  /// Distinct nonzero labels present, ascending.
  const std::vector<int>& labels() const { return labels_; }
  /// The image.
  const LabelImage& image() const { return image_; }

 private:
  /// The voxel walk: records the first `capacity` label changes into out[]; counts all of them
  /// when count_all, else stops after `capacity`.
  std::size_t walk(const Point3& a, const Point3& b, Intersection* out, std::size_t capacity,
                   bool count_all) const;
  /// The Trilinear counterpart of walk(): half-voxel sampling and bisection.
  std::size_t sampled_walk(const Point3& a, const Point3& b, Intersection* out,
                           std::size_t capacity, bool count_all) const;
  /// sampled_walk() on the compact labels `lab`.
  template <class T>
  std::size_t sampled_walk_in(const T* lab, const Point3& a, const Point3& b, Intersection* out,
                              std::size_t capacity, bool count_all) const;
  int nearest_label(const Point3& p) const;
  /// Coordinate along axis ax of the lower face of voxel i (i may be dims[ax]: the upper border).
  /// The one formula for every point placed on a voxel face (walk crossings, initial points):
  /// `centre - spacing / 2` rounds differently, and boundary points a few ulps off the plane of
  /// the others refine without end (caught by the split-ball triple-junction test).
  double face_coord(std::size_t ax, double i) const {
    return image_.origin[ax] + (i - 0.5) * image_.spacing[ax];
  }
  /// Trilinear: moves face-centre points onto the interpolated boundary (see the file comment).
  void snap_to_boundary(std::vector<InitialPoint>& points) const;
  int trilinear_label(const Point3& p) const;
  /// An interior voxel cell (between eight voxel centres) whose corners carry exactly two
  /// labels la = l[0] and lb: there the trilinear label is lb iff the margin wb - wa > 0 (ties
  /// to the smaller label), wa / wb the weights of la's / lb's corners.
  struct TwoLabelCell {
    long i0[3];
    int l[8];
    int la, lb;
    unsigned a;  ///< bit k set: l[k] == la
  };
  /// The cell of p if it is such a cell, and the margin at p (as cell_margin).
  bool two_label_cell(const Point3& p, TwoLabelCell& cell, double& margin) const;
  /// The margin wb - wa at p, computed as trilinear_label does; false if p is not in `cell`.
  bool cell_margin(const TwoLabelCell& cell, const Point3& p, double& margin) const;
  /// A root in [0, span] of the margin's cubic along p + s d (p in `cell`, margin g0 at p, the
  /// other sign at s = span), to about width / 16, or nothing when the polynomial's end signs
  /// do not bracket one.
  std::optional<double> margin_root(const TwoLabelCell& cell, const Point3& p, const Point3& d,
                                    double span, double g0, double width) const;
  /// Narrows [lo, hi] (label l_lo at a + lo d, l_hi at a + hi d, d = b - a) to width tol:
  /// regula falsi on the margin inside a two-label cell, bisection on labels elsewhere.
  void refine_change(const Point3& a, const Point3& d, const Point3& b, int l_lo, double tol,
                     double& lo, double& hi, int& l_hi) const;
  template <class T>
  int trilinear_label_in(const T* lab, const Point3& p) const;
  /// The voxel cell of p (between the voxel centres i0 and i0 + 1 on each axis) and p's
  /// fractions f in it; false when p is outside (-1, dims) on some axis (label 0), or NaN.
  bool cell_of(const Point3& p, long i0[3], double f[3]) const;
  /// Whether cell i0 (from cell_of: i0 >= -1) has its eight corners in the image: i0 >= 0 and
  /// i0 + 1 < dims on every axis, as unsigned comparisons.
  bool interior_cell(const long i0[3]) const {
    const auto& dm = image_.dims;
    return std::size_t(i0[0]) < dm[0] - 1 && std::size_t(i0[1]) < dm[1] - 1 &&
           std::size_t(i0[2]) < dm[2] - 1;
  }
  /// The trilinear label in cell i0 (from cell_of) at fractions f.
  template <class T>
  int cell_label(const T* lab, const long i0[3], const double f[3]) const;
  /// The trilinear label at fractions f in the interior cell whose lowest corner is voxel v.
  template <class T>
  int interior_label(const T* v, const double f[3]) const;
  /// cell_label of a cell that is not interior (corners outside the image count as label 0).
  int border_cell_label(const long i0[3], const double f[3]) const;
  /// The sampled walk's samples and their labels, two at a time (label_image_sampled_walk.cpp).
  template <class T>
  struct SamplePairs;
  /// Label of voxel number idx (x fastest) from the compact copy.
  int voxel(std::size_t idx) const { return lab8_.empty() ? int(lab16_[idx]) : int(lab8_[idx]); }

  LabelImage image_;
  LabelImageOptions options_;
  Box3 box_;
  Sphere3 sphere_;
  double inv_spacing_[3] = {1, 1, 1};  ///< 1 / spacing (trilinear label)
  double dims_d_[3] = {0, 0, 0};       ///< dims as doubles (trilinear label)
  std::vector<int> labels_;
  std::vector<std::uint8_t> lab8_;    ///< the labels as bytes when all are < 256, else empty
  std::vector<std::uint16_t> lab16_;  ///< else as 16 bits (labels <= 46340)
};

}  // namespace tessera::oracles
