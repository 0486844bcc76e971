/* Monte Carlo photon transport: one photon per work-item, the walk of core/mc_transport.h
 * (shared with the CPU reference, so the same seed gives the same photons), nine doubles
 * out per photon for the host to tally: exit distance, exit weight, absorbed, lost,
 * roulette's balance, the specular reflection at entry, and the exit's position. */
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#include "mc_transport.h"

__kernel void mc_trace(__global const sss_mc_setup* setup, ulong first, uint count,
                       __global double* out) {
  const uint i = (uint)get_global_id(0);
  if (i >= count) return;
  const sss_mc_setup m = *setup;
  const sss_mc_photon p = sss_mc_trace(&m, first + i);
  __global double* o = out + SSS_MC_PHOTON_DOUBLES * (size_t)i;
  o[0] = p.exit_distance;
  o[1] = p.exit_weight;
  o[2] = p.absorbed;
  o[3] = p.lost;
  o[4] = p.roulette;
  o[5] = p.specular;
  o[6] = p.exit_x;
  o[7] = p.exit_y;
  o[8] = p.exit_z;
}
