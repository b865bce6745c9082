// tms/core/checkpoint.hpp: what a run needs to continue bit-identically, as the host holds it. Files:
// tms/io/checkpoint.hpp.
#pragma once

#include <cstddef>
#include <vector>

#include "tms/core/particles.hpp"
#include "tms/walls/motion.hpp"
#include "tms/walls/wall_action.hpp"

namespace tms {

// A contact as the host sees it.
template <class State>
struct ContactRecord {
  int i, j;        // particles, i < j
  double overlap;  // delta [m] (< 0: listed neighbour, not touching)
  bool active;     // the law's contact state is live (for a touching-only law: the pair touches)
  State state;
};

// Everything a run needs to continue bit-identically: the particles (every state field, the user
// fields too), the clock, every contact's state and, with walls, every particle-wall contact's and
// each wall's motion. The neighbour list is rebuilt on resume; results do not depend on when it was
// built (each pair's state is keyed by the pair).
template <class State>
struct Checkpoint {
  ParticleSet particles;
  double time = 0;
  std::size_t steps = 0;
  std::vector<ContactRecord<State>> contacts;  // active contacts only are needed
  std::vector<WallContactRecord<State>> wall_contacts;  // every (particle, wall) slot that holds something
  std::vector<WallMotionState> walls;                   // each wall's motion, in the WallSet's order
};

}  // namespace tms
