// Procedural 2-D noise for terrain and albedo: hash-based gradient (Perlin)
// noise and its multi-octave sums, fBm and Musgrave's hetero terrain (the
// "hetero" noise of Blender's A.N.T. Landscape). Pure functions of (x, y,
// seed) built from integer hashing and arithmetic only, so every platform
// gives the same values.
#ifndef FLS3D_DATASETS_NOISE_H_
#define FLS3D_DATASETS_NOISE_H_

#include <cstdint>

namespace fls3d {

// Gradient noise at (x, y) [lattice units], roughly in [-1, 1], zero at
// lattice points, C2-smooth (quintic fade).
double GradientNoise(double x, double y, uint64_t seed);

struct OctaveOptions {
  int octaves = 6;          // number of summed octaves
  double lacunarity = 2.0;  // frequency ratio between octaves
  double gain = 0.5;        // amplitude ratio between octaves (roughness)
  double offset = 1.0;      // hetero terrain only: Musgrave's offset
};

// Fractional Brownian motion: sum_i gain^i N(lacunarity^i p), normalized by
// the sum of amplitudes (so roughly in [-1, 1]). Each octave uses its own
// seed so that octaves do not align at the origin.
double Fbm(double x, double y, const OctaveOptions& options, uint64_t seed);

// Musgrave's hetero terrain: v = offset + N(p); for each further octave i,
// v += (N(l^i p) + offset) gain^i v. Smooth low regions, rough high ones.
double HeteroTerrain(double x, double y, const OctaveOptions& options,
                     uint64_t seed);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_NOISE_H_
