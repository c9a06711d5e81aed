#include "cell/sim/contact_prefilter.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

namespace cell::sim {
namespace {

// Half extents along the world axes of geom g's bounding box; false if unbounded (plane,
// height field) and the pair must go on to MuJoCo's tests.
bool half_extents(const mjModel* m, const mjData* d, int g, mjtNum ext[3]) {
  const mjtNum* size = m->geom_size + 3 * g;
  const mjtNum* r = d->geom_xmat + 9 * g;  // row-major: column j is the geom's axis j in world
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      ext[0] = ext[1] = ext[2] = size[0];
      return true;
    case mjGEOM_CAPSULE:  // a segment of half length size[1] along the local z, radius size[0]
      for (int i = 0; i < 3; ++i) ext[i] = std::abs(r[3 * i + 2]) * size[1] + size[0];
      return true;
    case mjGEOM_CYLINDER:  // inside its box (radius, radius, half length)
      for (int i = 0; i < 3; ++i)
        ext[i] = (std::abs(r[3 * i]) + std::abs(r[3 * i + 1])) * size[0] + std::abs(r[3 * i + 2]) * size[1];
      return true;
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      for (int i = 0; i < 3; ++i)
        ext[i] = std::abs(r[3 * i]) * size[0] + std::abs(r[3 * i + 1]) * size[1] + std::abs(r[3 * i + 2]) * size[2];
      return true;
    case mjGEOM_MESH:  // its bounding sphere: what MuJoCo tests anyway
      ext[0] = ext[1] = ext[2] = m->geom_rbound[g];
      return true;
    default:
      return false;
  }
}

// Half sizes of the box around geom g in its own frame; false if it has none here (sphere:
// MuJoCo's sphere tests are as cheap; mesh; unbounded geoms).
bool box_half_sizes(const mjModel* m, int g, mjtNum h[3]) {
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_CAPSULE:
      h[0] = h[1] = size[0];
      h[2] = size[1] + size[0];
      return true;
    case mjGEOM_CYLINDER:
      h[0] = h[1] = size[0];
      h[2] = size[1];
      return true;
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      h[0] = size[0];
      h[1] = size[1];
      h[2] = size[2];
      return true;
    default:
      return false;
  }
}

// True if the oriented boxes around g1 and g2, grown by `margin`, are apart: the separating
// axis test over the 15 axes of two boxes (Gottschalk et al., OBBTree, 1996).
bool boxes_apart(const mjModel* m, const mjData* d, int g1, int g2, mjtNum margin) {
  mjtNum a[3], b[3];
  if (!box_half_sizes(m, g1, a) || !box_half_sizes(m, g2, b)) return false;
  const mjtNum* ra = d->geom_xmat + 9 * g1;
  const mjtNum* rb = d->geom_xmat + 9 * g2;
  const mjtNum* pa = d->geom_xpos + 3 * g1;
  const mjtNum* pb = d->geom_xpos + 3 * g2;
  // r[i][j] = axis i of box 1 . axis j of box 2; t = centre offset in box 1's frame
  mjtNum r[3][3], abs_r[3][3], t[3];
  // near-parallel edges make cross-product axes degenerate: the epsilon keeps them
  // conservative (a larger threshold only rejects less)
  constexpr mjtNum kEps = 1e-9;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r[i][j] = ra[i] * rb[j] + ra[3 + i] * rb[3 + j] + ra[6 + i] * rb[6 + j];
      abs_r[i][j] = std::abs(r[i][j]) + kEps;
    }
  }
  const mjtNum dp[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
  for (int i = 0; i < 3; ++i) t[i] = ra[i] * dp[0] + ra[3 + i] * dp[1] + ra[6 + i] * dp[2];
  // the cross-product axes are not unit vectors (length <= 1): adding the whole margin to
  // their thresholds is conservative
  for (int i = 0; i < 3; ++i)  // box 1's axes
    if (std::abs(t[i]) > a[i] + b[0] * abs_r[i][0] + b[1] * abs_r[i][1] + b[2] * abs_r[i][2] + margin) return true;
  for (int j = 0; j < 3; ++j) {  // box 2's axes
    const mjtNum tj = t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j];
    if (std::abs(tj) > a[0] * abs_r[0][j] + a[1] * abs_r[1][j] + a[2] * abs_r[2][j] + b[j] + margin) return true;
  }
  for (int i = 0; i < 3; ++i) {  // axis i of box 1 x axis j of box 2
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const mjtNum ra_ = a[i1] * abs_r[i2][j] + a[i2] * abs_r[i1][j];
      const mjtNum rb_ = b[j1] * abs_r[i][j2] + b[j2] * abs_r[i][j1];
      if (std::abs(t[i2] * r[i1][j] - t[i1] * r[i2][j]) > ra_ + rb_ + margin) return true;
    }
  }
  return false;
}

// mjfConFilt: nonzero rejects the pair.
int prefilter(const mjModel* m, mjData* d, int g1, int g2) {
  // MuJoCo's own rule first (a user filter replaces it)
  const int ct1 = m->geom_contype[g1], ca1 = m->geom_conaffinity[g1];
  const int ct2 = m->geom_contype[g2], ca2 = m->geom_conaffinity[g2];
  if (!((ct1 & ca2) || (ct2 & ca1))) return 1;
  // a contact is made within the larger of the two margins (MuJoCo's rule for geom pairs)
  const mjtNum margin = std::fmax(m->geom_margin[g1], m->geom_margin[g2]);
  const mjtNum* p1 = d->geom_xpos + 3 * g1;
  const mjtNum* p2 = d->geom_xpos + 3 * g2;
  // MuJoCo's bounding-sphere test, which it would do next anyway, is the cheapest, so it
  // goes first (rbound 0: a plane or height field, unbounded)
  const mjtNum r1 = m->geom_rbound[g1], r2 = m->geom_rbound[g2];
  if (r1 > 0 && r2 > 0) {
    const mjtNum dx = p1[0] - p2[0], dy = p1[1] - p2[1], dz = p1[2] - p2[2];
    const mjtNum reach = r1 + r2 + margin;
    if (dx * dx + dy * dy + dz * dz > reach * reach) return 1;
  }
  mjtNum e1[3], e2[3];
  if (!half_extents(m, d, g1, e1) || !half_extents(m, d, g2, e2)) return 0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(p1[i] - p2[i]) > e1[i] + e2[i] + margin) return 1;
  // world-aligned boxes of tilted, long parts overlap often: their own boxes are tighter
  return boxes_apart(m, d, g1, g2, margin) ? 1 : 0;
}

}  // namespace

void use_contact_prefilter(bool enabled) { mjcb_contactfilter = enabled ? prefilter : nullptr; }

}  // namespace cell::sim
