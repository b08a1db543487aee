// The option tables of fls3d.solve and fls3d.diagnose (bind_options.cc).
#ifndef FLS3D_PYTHON_OPTIONS_H_
#define FLS3D_PYTHON_OPTIONS_H_

#include "python/bindings.h"
#include "python/option_table.h"
#include "solver/elevation_diagnosis.h"
#include "solver/elevation_solver.h"

namespace fls3d {
namespace python {

const OptionTable<ElevationSolverOptions>& SolverOptionTable();
const OptionTable<DiagnosisOptions>& DiagnosisOptionTable();
// The solver's defaults with num_threads = 0 (every core, the CLI's default).
ElevationSolverOptions DefaultSolverOptions();
// Resolves num_threads <= 0 to every core, then ValueError with Check's
// message in flag names (apps/flag_errors.h), the CLI's message.
void CheckSolverOptions(ElevationSolverOptions* options);
void CheckDiagnosisOptions(const DiagnosisOptions& options);

}  // namespace python
}  // namespace fls3d

#endif  // FLS3D_PYTHON_OPTIONS_H_
