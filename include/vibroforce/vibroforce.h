/* vibroforce.h - the whole public C API in one include: the model
 * parameters and statuses, the closed forms and the simulator, the
 * certified steady push, k_c and the speed for a force, the flexure, the
 * design, studies and the fit (docs/model.md). Build against it with
 * `pkg-config --cflags --libs vibroforce`; it needs no Ceres, Eigen or
 * NLopt headers. The API is 0.x: option structs with a _default()
 * function may still gain fields. */
#ifndef VIBROFORCE_VIBROFORCE_H
#define VIBROFORCE_VIBROFORCE_H

#include "vibroforce/version.h"
#include "vibroforce/status.h"
#include "vibroforce/params.h"
#include "vibroforce/signal.h"
#include "vibroforce/phase.h"
#include "vibroforce/onset.h"
#include "vibroforce/locomotion.h"
#include "vibroforce/planar.h"
#include "vibroforce/sim.h"
#include "vibroforce/steady.h"
#include "vibroforce/inverse.h"
#include "vibroforce/kc_curve.h"
#include "vibroforce/flexure.h"
#include "vibroforce/grid.h"
#include "vibroforce/design.h"
#include "vibroforce/study.h"
#include "vibroforce/fit.h"
#include "vibroforce/uq.h"

#endif
