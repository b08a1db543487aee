// ARIS beam tables (beam_angles_*.csv: `beam,center_deg,left_deg,right_deg`,
// one row per ARIS beam index, Sound Metrics' approximate tables) and the
// per-model sensor facts fls3d needs: which table fits a beam count, and the
// elevation aperture of each model.
//
// Sign convention (docs/aris_import.md): the tables give ARIS beam 0, the
// right-most beam, the most negative angle, so a table angle is positive to
// the LEFT. Our sonar frame puts +y (positive azimuth) to the RIGHT (a fan
// view draws it to the right, FORMAT.md column 0 = most negative azimuth),
// and our column j holds ARIS beam (beams − 1 − j). Hence
//   beam_angles_deg[j] = −center_deg[beams − 1 − j],
// strictly increasing in j. With +y to the right and z = x × y, +z points
// down: a positive elevation is below the sonar's horizontal plane.
#ifndef FLS3D_ARIS_ARIS_BEAM_TABLE_H_
#define FLS3D_ARIS_ARIS_BEAM_TABLE_H_

#include <string>
#include <vector>

#include "solver/sonar_model.h"

namespace fls3d {

// One row of a table, in the table's own convention (positive = left).
struct ArisBeam {
  double center_deg = 0.0;
  double left_deg = 0.0;   // lower edge (the table's column name)
  double right_deg = 0.0;  // upper edge
};

struct ArisBeamTable {
  std::string source;           // file path, or "built-in <name>"
  std::vector<ArisBeam> beams;  // indexed by ARIS beam
};

// Parses a table. Errors name the source, the line and the column: missing
// columns, non-numeric values, beam indices not 0, 1, 2, ... in order, fewer
// than 2 beams, centres not strictly increasing, or an edge on the wrong side
// of its centre.
bool ParseArisBeamTable(const std::string& text, const std::string& source,
                        ArisBeamTable* table, std::string* error);
bool ReadArisBeamTable(const std::string& path, ArisBeamTable* table,
                       std::string* error);

// The file name of the Sound Metrics table for a beam count (48:
// beam_angles_ARIS1800_1200_48.csv, 96: ..._ARIS1800_96, 64 and 128: the
// ARIS3000 tables), or "" for other counts.
std::string ArisBeamTableName(int num_beams);
// That table, compiled into fls3d (a byte-exact copy of testdata/aris, see
// aris_beam_tables_data.cc). False with a message for other beam counts.
bool BuiltInArisBeamTable(int num_beams, ArisBeamTable* table,
                          std::string* error);
// The built-in CSV text for a table name, or nullptr.
const char* BuiltInArisBeamTableText(const std::string& name);

// ARIS models, from the PingMode beam count unless named with --model.
enum class ArisModel { kUnknown, kAris1200, kAris1800, kAris3000 };
// "1200", "1800", "3000" (also "ARIS1800", "aris3000", ...); false otherwise.
bool ParseArisModel(const std::string& name, ArisModel* model);
std::string ArisModelName(ArisModel model);
// Whether a model records this many beams (1200: 48; 1800: 48, 96; 3000: 64,
// 128).
bool ArisModelHasBeams(ArisModel model, int num_beams);
// The model implied by a beam count: 48 or 96 -> ARIS 1800 (48 beams is also
// the ARIS 1200; their tables and apertures are the same), 64 or 128 ->
// ARIS 3000.
ArisModel ArisModelFromBeams(int num_beams);
// Elevation aperture [deg] with the standard lens: 14 for every ARIS
// Explorer model (1200, 1800, 3000; Sound Metrics' data sheets).
double ArisElevationApertureDeg(ArisModel model);

// Sets num_beams, beam_angles_deg (per image column, mapping above) and
// azimuth_fov_deg = the upper edge of the last beam minus the lower edge of
// the first, from a table whose beam count must equal `num_beams`.
bool ApplyArisBeamTable(const ArisBeamTable& table, int num_beams,
                        SonarGeometry* geometry, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_ARIS_ARIS_BEAM_TABLE_H_
