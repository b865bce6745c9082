// tms/core/schedule.hpp: the step schedules (kept for code that includes this header; each schedule
// lives in a file of its own under tms/schedule/).
#pragma once

#include "tms/schedule/fused.hpp"
#include "tms/schedule/gather.hpp"
#include "tms/schedule/schedule.hpp"
