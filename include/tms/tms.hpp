// tms/tms.hpp: the umbrella header: every physics and core header of tms (no io, no backend).
// Include a backend header too: <tms/backend/openmp.hpp> or <tms/backend/cuda.hpp>.
#pragma once

#include "tms/concepts.hpp"
#include "tms/config.hpp"
#include "tms/contact/geometry.hpp"
#include "tms/contact/hertz_mindlin.hpp"
#include "tms/contact/no_force.hpp"
#include "tms/contact/regime.hpp"
#include "tms/contact/repulsion.hpp"
#include "tms/contact/sintering.hpp"
#include "tms/contact/timescales.hpp"
#include "tms/contact/tms_law.hpp"
#include "tms/core/integrator.hpp"
#include "tms/core/particle_arrays.hpp"
#include "tms/core/particles.hpp"
#include "tms/core/simulation.hpp"
#include "tms/core/vec3.hpp"
#include "tms/neighbor/cell_grid.hpp"
#include "tms/neighbor/verlet_list.hpp"
#include "tms/thermal/heat_model.hpp"
