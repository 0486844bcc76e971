/* Clenshaw's sum in Reinsch's form (core/sphere_recurrences.h) of the sphere's correction
 * series, for every sample of every job (channel × side of the sphere) at once.
 * Work-item (i, j): samples [i·SSS_GROUP, (i+1)·SSS_GROUP) of job j, as SSS_ACCUMULATORS
 * independent vectors of SSS_LANES samples each, so the FMA latency is hidden.
 * Build options: -DSSS_HAVE_FP64 (mixed float/double, or double), -DSSS_ACCUMULATORS=N,
 * -DSSS_FLOAT_LANES=L, -DSSS_DOUBLE_LANES=L. */
#ifdef SSS_HAVE_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif

#define SSS_FMA(a, b, c) fma((a), (b), (c))
#include "sphere_recurrences.h"
#include "series_job.h"

#define SSS_CAT_(a, b) a##b
#define SSS_CAT(a, b) SSS_CAT_(a, b)
#define floatv SSS_CAT(float, SSS_FLOAT_LANES)
#define vload_floatv SSS_CAT(vload, SSS_FLOAT_LANES)
#define vstore_floatv SSS_CAT(vstore, SSS_FLOAT_LANES)
#define convert_floatv SSS_CAT(convert_float, SSS_FLOAT_LANES)

#define SSS_GROUP (SSS_ACCUMULATORS * SSS_FLOAT_LANES)

/* The float part: orders terms-1 down to max(split, 1), from zero state. */
#define SSS_FLOAT_LOOP(job, uf, F, w)                                            \
  do {                                                                          \
    __global const float* gf = gamma_f + (job).gamma_offset;                    \
    for (uint k = (job).terms - 1; k >= (job).split && k >= 1 && k < (job).terms; --k) { \
      const floatv a = alpha_f[k], b = beta_f[k], g = gf[k];                    \
      _Pragma("unroll") for (int v = 0; v < SSS_ACCUMULATORS; ++v)              \
          SSS_REINSCH_STEP(F[v], w[v], uf[v], a, b, g);                         \
    }                                                                           \
  } while (0)

#ifdef SSS_HAVE_FP64
#define doublev SSS_CAT(double, SSS_DOUBLE_LANES)
#define vload_doublev SSS_CAT(vload, SSS_DOUBLE_LANES)
#define vstore_doublev SSS_CAT(vstore, SSS_DOUBLE_LANES)
#define convert_doublev SSS_CAT(convert_double, SSS_DOUBLE_LANES)
#define vload_float_as_doublev SSS_CAT(vload, SSS_DOUBLE_LANES)
/* Double vectors per float vector; the double part runs in that many passes so that
 * each pass keeps SSS_ACCUMULATORS vectors in registers. */
#define SSS_PASSES (SSS_FLOAT_LANES / SSS_DOUBLE_LANES)

/* Mixed precision (split < terms) or double (split = terms): the high orders, whose
 * weight in the error model is small, in float; the rest in double from the float state. */
__kernel void reinsch_sum(__global const sss_series_job* jobs,
                          __global const float* alpha_f, __global const float* beta_f,
                          __global const float* gamma_f, __global const double* alpha_d,
                          __global const double* beta_d, __global const double* gamma_d,
                          __global const double* u, __global const double* c0,
                          __global double* out) {
  const sss_series_job job = jobs[get_global_id(1)];
  const uint first = (uint)get_global_id(0) * SSS_GROUP;
  if (first >= job.samples) return;
  __global const double* u_group = u + job.u_offset + first;

  float F_state[SSS_GROUP], w_state[SSS_GROUP];
  if (job.split < job.terms) {
    floatv F[SSS_ACCUMULATORS], w[SSS_ACCUMULATORS], uf[SSS_ACCUMULATORS];
    for (int v = 0; v < SSS_ACCUMULATORS; ++v) {
      uf[v] = convert_floatv(SSS_CAT(vload, SSS_FLOAT_LANES)(v, u_group));
      F[v] = (floatv)(0.0f);
      w[v] = (floatv)(0.0f);
    }
    SSS_FLOAT_LOOP(job, uf, F, w);
    for (int v = 0; v < SSS_ACCUMULATORS; ++v) {
      vstore_floatv(F[v], v, F_state);
      vstore_floatv(w[v], v, w_state);
    }
  } else {
    for (int i = 0; i < SSS_GROUP; ++i) F_state[i] = w_state[i] = 0.0f;
  }

  __global const double* gd = gamma_d + job.gamma_offset;
  const uint top = min(job.split, job.terms);
  const double c_0 = c0[job.c0_index];
  for (int pass = 0; pass < SSS_PASSES; ++pass) {
    doublev F[SSS_ACCUMULATORS], w[SSS_ACCUMULATORS], ud[SSS_ACCUMULATORS];
    for (int v = 0; v < SSS_ACCUMULATORS; ++v) {
      const int vector = pass * SSS_ACCUMULATORS + v;
      F[v] = convert_doublev(vload_float_as_doublev(vector, F_state));
      w[v] = convert_doublev(vload_float_as_doublev(vector, w_state));
      ud[v] = vload_doublev(vector, u_group);
    }
    for (uint k = top - 1; k >= 1 && k < top; --k) {
      const doublev a = alpha_d[k], b = beta_d[k], g = gd[k];
#pragma unroll
      for (int v = 0; v < SSS_ACCUMULATORS; ++v) SSS_REINSCH_STEP(F[v], w[v], ud[v], a, b, g);
    }
    for (int v = 0; v < SSS_ACCUMULATORS; ++v)
      vstore_doublev(SSS_REINSCH_FINISH(F[v], w[v], c_0), pass * SSS_ACCUMULATORS + v,
                     out + job.out_offset + first);
  }
}

#else /* no fp64: float throughout */

__kernel void reinsch_sum(__global const sss_series_job* jobs,
                          __global const float* alpha_f, __global const float* beta_f,
                          __global const float* gamma_f, __global const float* u,
                          __global const float* c0, __global float* out) {
  const sss_series_job job = jobs[get_global_id(1)];
  const uint first = (uint)get_global_id(0) * SSS_GROUP;
  if (first >= job.samples) return;
  __global const float* u_group = u + job.u_offset + first;
  floatv F[SSS_ACCUMULATORS], w[SSS_ACCUMULATORS], uf[SSS_ACCUMULATORS];
  for (int v = 0; v < SSS_ACCUMULATORS; ++v) {
    uf[v] = vload_floatv(v, u_group);
    F[v] = (floatv)(0.0f);
    w[v] = (floatv)(0.0f);
  }
  SSS_FLOAT_LOOP(job, uf, F, w);
  const float c_0 = c0[job.c0_index];
  for (int v = 0; v < SSS_ACCUMULATORS; ++v)
    vstore_floatv(SSS_REINSCH_FINISH(F[v], w[v], c_0), v, out + job.out_offset + first);
}

#endif
