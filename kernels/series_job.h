/* The host/kernel parameter block of one Legendre sum (one channel, one side of the
 * sphere), declared once for C++ and OpenCL C. All fields 32-bit; the host checks the
 * layout with static_assert (kernels/opencl_series.cpp). */
#ifndef SSS_SERIES_JOB_H
#define SSS_SERIES_JOB_H

#ifdef __OPENCL_VERSION__
typedef uint sss_u32;
#else
#include <stdint.h>
typedef uint32_t sss_u32;
#endif

typedef struct {
  sss_u32 gamma_offset;  /* into the gamma tables: c_k/k (signs alternated on the far side) */
  sss_u32 terms;         /* M + 1 */
  sss_u32 split;         /* orders k >= split are summed in float, k < split in double */
  sss_u32 u_offset;      /* first sample of this job in u */
  sss_u32 samples;       /* padded to a whole number of work-items */
  sss_u32 out_offset;    /* first output of this job */
  sss_u32 c0_index;      /* index of c_0 in the c0 table */
  sss_u32 reserved;
} sss_series_job;

#endif /* SSS_SERIES_JOB_H */
