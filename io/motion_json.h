// The refined source motions of refine_motion (solver/motion_posterior.h) as
// JSON, for NAME.report.json and NAME.diagnosis.json
// (docs/format_extensions.md).
#ifndef FLS3D_IO_MOTION_JSON_H_
#define FLS3D_IO_MOTION_JSON_H_

#include <nlohmann/json.hpp>

#include "solver/elevation_solver.h"

namespace fls3d {

// One object per source (0 = prev, 1 = next): `source_from_target` (tx, ty,
// tz [m], qx, qy, qz, qw), `correction` (ω_x, ω_y, ω_z [deg], t_x, t_y, t_z
// [m] from the given motion), and per component `prior_sigma`,
// `posterior_sigma`, `sigma_given_elevation`, `correlation_with_elevation`
// and `fixed_by_images` (same units and order as `correction`).
nlohmann::ordered_json RefinedMotionsJson(const ElevationSolution& solution);

// The elevation error the refined motions' remaining uncertainty implies
// (solver/motion_block.h ElevationErrorFromMotion): `expected_mae_rad`, its
// share per motion component `of_component_rad` {wx .. tz} (the cross terms
// left out, so they do not add up) and the `dominant_component`.
nlohmann::ordered_json MotionElevationErrorJson(
    const ElevationSolution& solution);

}  // namespace fls3d

#endif  // FLS3D_IO_MOTION_JSON_H_
