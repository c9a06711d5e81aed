#pragma once
// A cheaper first test of MuJoCo's collision candidates.
//
// MuJoCo 2.2 runs the narrow phase on every geom pair whose bounding spheres overlap. The
// cell's parts are rings of small boxes around thin pins, so nearly every box is a
// candidate for every pin although few can touch; the box-capsule tests were half the cost
// of a simulated second. The prefilter, installed as MuJoCo's contact filter, first applies
// MuJoCo's own contype/conaffinity rule, then rejects pairs whose bounding spheres, whose
// world-aligned bounding boxes, or whose oriented boxes (separating axes), each grown by the
// pair's margin, are apart. Such a pair cannot produce a contact, so the simulation is the
// same, step for step (tests/sim/test_contact_prefilter.cpp).

namespace cell::sim {

/// Installs (true, what every SceneModel does) or removes (false: MuJoCo's own filter, to
/// compare) the prefilter. Process-wide, like every MuJoCo callback: do not switch it while
/// another thread steps a simulation.
void use_contact_prefilter(bool enabled);

}  // namespace cell::sim
