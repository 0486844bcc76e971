/* One photon's random walk through a sphere or a half-space, in plain C shared by the CPU
 * reference (core/monte_carlo.cpp) and the OpenCL kernel (kernels/mc_transport.cl), so
 * both backends draw the same numbers and take the same steps for the same seed.
 *
 * Geometry: the sphere is centred at the origin; the half-space is z < 0. Two lights:
 * - the pencil beam enters normally at the pole (0, 0, R0), or the half-space's origin,
 *   heading along −z with weight 1 (the host multiplies by the entry's Fresnel
 *   transmittance);
 * - the distant light comes from +z: the photon starts at a uniform point of the sphere's
 *   projected disk, hits the sphere above it, and is reflected specularly (Fresnel, sampled)
 *   or refracted in (Snell) with weight 1.
 * Inside, the first interaction is at an exponentially distributed depth.
 * Absorption by weight (w ← w·σs/σt at each interaction), isotropic or Henyey–Greenstein
 * scattering, Fresnel reflection and total internal reflection at the boundary (unpolarised,
 * sampled), Russian roulette below a weight threshold (unbiased: survivors are boosted).
 * Random numbers: Philox4x32-10 (Salmon et al., SC'11), counter = (photon index, block),
 * key = seed: every photon has its own stream, whatever the thread or work-item. */
#ifndef SSS_MC_TRANSPORT_H
#define SSS_MC_TRANSPORT_H

#ifdef __OPENCL_VERSION__
typedef uint sss_u32;
typedef ulong sss_u64;
#define SSS_MC_FN inline
#else
#include <math.h>
#include <stdint.h>
typedef uint32_t sss_u32;
typedef uint64_t sss_u64;
#define SSS_MC_FN static inline
#endif

/* What the host sets up, shared byte for byte with the kernel (static_assert on the host). */
typedef struct {
  double sigma_s, sigma_a; /* mm^-1: scattering (σs, with g) and absorption */
  double g;                /* Henyey–Greenstein anisotropy; 0: isotropic */
  double eta;              /* n_inside / n_outside */
  double radius;           /* mm; 0: the half-space */
  double roulette_threshold, roulette_survival;
  sss_u32 seed_lo, seed_hi;
  sss_u32 max_interactions; /* a photon still inside after this many is counted lost */
  sss_u32 light;            /* SSS_MC_LIGHT_PENCIL or SSS_MC_LIGHT_DIRECTIONAL (sphere only) */
  /* Semi-axes of an ellipsoid x²/a² + y²/b² + z²/c² = 1, mm (issue #23); all 0: the sphere
   * of `radius` (or the half-space). The pencil enters at the pole (0, 0, c). */
  double axis_a, axis_b, axis_c;
} sss_mc_setup;

enum { SSS_MC_LIGHT_PENCIL = 0, SSS_MC_LIGHT_DIRECTIONAL = 1 };

/* What one photon did. */
typedef struct {
  /* Geodesic distance of the exit from the pole (0, 0, R0), R0 times the angle between the
   * exit's normal and +z (sphere), or the exit's radius (half-space), mm; −1: none. */
  double exit_distance;
  double exit_weight;   /* weight that left through the surface */
  double absorbed;      /* weight absorbed in the medium */
  double lost;          /* weight left inside at the interaction cap */
  double roulette;      /* weight added by roulette survivors minus weight it removed */
  double specular;      /* weight reflected at entry: 0 or 1 (distant light only) */
  double exit_x, exit_y, exit_z; /* where it left, mm (0 when it did not) */
} sss_mc_photon;
#define SSS_MC_PHOTON_DOUBLES 9 /* the kernel's output per photon: the fields in order */

/* ---- Philox4x32-10 ---- */

SSS_MC_FN void sss_philox4x32_10(sss_u32 c0, sss_u32 c1, sss_u32 c2, sss_u32 c3, sss_u32 k0,
                                 sss_u32 k1, sss_u32* out) {
  for (int round = 0; round < 10; ++round) {
    const sss_u64 p0 = (sss_u64)0xD2511F53u * c0, p1 = (sss_u64)0xCD9E8D57u * c2;
    const sss_u32 hi0 = (sss_u32)(p0 >> 32), lo0 = (sss_u32)p0;
    const sss_u32 hi1 = (sss_u32)(p1 >> 32), lo1 = (sss_u32)p1;
    c0 = hi1 ^ c1 ^ k0;
    c1 = lo1;
    c2 = hi0 ^ c3 ^ k1;
    c3 = lo0;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  out[0] = c0;
  out[1] = c1;
  out[2] = c2;
  out[3] = c3;
}

typedef struct {
  sss_u32 photon_lo, photon_hi, key_lo, key_hi;
  sss_u32 block; /* Philox blocks drawn so far */
  sss_u32 words[4];
  int next; /* next unused pair: 0 or 2; 4: draw a new block */
} sss_rng;

SSS_MC_FN void sss_rng_init(sss_rng* r, sss_u64 photon, sss_u32 key_lo, sss_u32 key_hi) {
  r->photon_lo = (sss_u32)photon;
  r->photon_hi = (sss_u32)(photon >> 32);
  r->key_lo = key_lo;
  r->key_hi = key_hi;
  r->block = 0;
  r->next = 4;
}

/* Uniform in (0, 1): 53 random bits, offset by half a step so that log(u) is finite. */
SSS_MC_FN double sss_uniform(sss_rng* r) {
  if (r->next == 4) {
    sss_philox4x32_10(r->photon_lo, r->photon_hi, r->block, 0u, r->key_lo, r->key_hi, r->words);
    ++r->block;
    r->next = 0;
  }
  const sss_u64 bits = ((sss_u64)(r->words[r->next] >> 5) << 26) | (sss_u64)(r->words[r->next + 1] >> 6);
  r->next += 2;
  return ((double)bits + 0.5) * (1.0 / 9007199254740992.0); /* 2^-53 */
}

/* ---- optics ---- */

/* Unpolarised Fresnel reflectance leaving the medium (index eta) into index 1, at the
 * cosine cos_i of the angle of incidence inside; 1 beyond the critical angle. */
SSS_MC_FN double sss_fresnel_out(double eta, double cos_i) {
  if (eta == 1.0) return 0.0;
  const double sin_t2 = eta * eta * (1.0 - cos_i * cos_i);
  if (sin_t2 >= 1.0) return 1.0;
  const double cos_t = sqrt(1.0 - sin_t2);
  const double rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const double rp = (eta * cos_t - cos_i) / (eta * cos_t + cos_i);
  return 0.5 * (rs * rs + rp * rp);
}

/* Unpolarised Fresnel reflectance entering the medium from index 1 at the incidence cosine
 * cos_i, and the refracted ray's cosine (Snell: sin θt = sin θi / eta). The reflectance is
 * the same from both sides of a pair of Snell angles, so this is sss_fresnel_out at θt. */
SSS_MC_FN double sss_fresnel_in(double eta, double cos_i, double* cos_t) {
  *cos_t = sqrt(1.0 - (1.0 - cos_i * cos_i) / (eta * eta));
  return sss_fresnel_out(eta, *cos_t);
}

/* New direction after scattering by cos θ = mu from (ux, uy, uz) (MCML's rotation). */
SSS_MC_FN void sss_scatter(double* ux, double* uy, double* uz, double g, sss_rng* r) {
  double mu;
  const double xi = sss_uniform(r);
  if (g == 0.0) {
    mu = 2.0 * xi - 1.0;
  } else {
    const double f = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
    mu = (1.0 + g * g - f * f) / (2.0 * g);
  }
  const double phi = 6.283185307179586 * sss_uniform(r);
  const double sin_t = sqrt(fmax(0.0, 1.0 - mu * mu));
  const double cp = cos(phi), sp = sin(phi);
  const double x = *ux, y = *uy, z = *uz;
  if (fabs(z) > 0.99999) {
    *ux = sin_t * cp;
    *uy = sin_t * sp;
    *uz = z > 0 ? mu : -mu;
  } else {
    const double s = sqrt(1.0 - z * z);
    *ux = sin_t * (x * z * cp - y * sp) / s + x * mu;
    *uy = sin_t * (y * z * cp + x * sp) / s + y * mu;
    *uz = -sin_t * cp * s + z * mu;
  }
}

/* ---- the entry ---- */

/* A point on the surface and a direction into the medium. */
typedef struct {
  double x, y, z, ux, uy, uz;
} sss_mc_ray;

/* The distant light from +z onto a sphere of radius R0: the disk point at radius
 * R0 sqrt(u) (uniform in area) lies under the sphere point whose normal n has
 * cos θi = n·z = sqrt(1 − u). Returns 0 when Fresnel reflects the photon; else *ray is
 * the refracted ray t = d/η + (cos θi/η − cos θt) n, d = −z. */
SSS_MC_FN int sss_mc_directional_entry(double radius, double eta, sss_rng* r, sss_mc_ray* ray) {
  const double u = sss_uniform(r), phi = 6.283185307179586 * sss_uniform(r);
  const double sin_i = sqrt(u), cos_i = sqrt(1.0 - u);
  const double nx = sin_i * cos(phi), ny = sin_i * sin(phi), nz = cos_i;
  double cos_t;
  if (sss_uniform(r) < sss_fresnel_in(eta, cos_i, &cos_t)) return 0;
  const double along_n = cos_i / eta - cos_t;
  ray->x = radius * nx;
  ray->y = radius * ny;
  ray->z = radius * nz;
  ray->ux = along_n * nx;
  ray->uy = along_n * ny;
  ray->uz = along_n * nz - 1.0 / eta;
  return 1;
}

/* The distant light from +z onto the ellipsoid: the projected ellipse's point
 * (a sqrt(u) cos φ, b sqrt(u) sin φ), uniform in area, lies under the surface point whose
 * outward normal is ∝ (x/a², y/b², z/c²). As sss_mc_directional_entry otherwise. */
SSS_MC_FN int sss_mc_ellipsoid_entry(const sss_mc_setup* m, sss_rng* r, sss_mc_ray* ray) {
  const double u = sss_uniform(r), phi = 6.283185307179586 * sss_uniform(r);
  const double x = m->axis_a * sqrt(u) * cos(phi), y = m->axis_b * sqrt(u) * sin(phi);
  const double z = m->axis_c * sqrt(fmax(0.0, 1.0 - u));
  double nx = x / (m->axis_a * m->axis_a), ny = y / (m->axis_b * m->axis_b), nz = z / (m->axis_c * m->axis_c);
  const double inv = 1.0 / sqrt(nx * nx + ny * ny + nz * nz);
  nx *= inv;
  ny *= inv;
  nz *= inv;
  const double cos_i = nz;
  double cos_t;
  if (sss_uniform(r) < sss_fresnel_in(m->eta, cos_i, &cos_t)) return 0;
  const double along_n = cos_i / m->eta - cos_t;
  ray->x = x;
  ray->y = y;
  ray->z = z;
  ray->ux = along_n * nx;
  ray->uy = along_n * ny;
  ray->uz = along_n * nz - 1.0 / m->eta;
  return 1;
}

/* ---- the walk ---- */

SSS_MC_FN sss_mc_photon sss_mc_trace(const sss_mc_setup* m, sss_u64 photon) {
  sss_rng rng;
  sss_rng_init(&rng, photon, m->seed_lo, m->seed_hi);
  const double sigma_t = m->sigma_s + m->sigma_a, albedo = m->sigma_s / sigma_t;
  const int ellipsoid = m->axis_a > 0.0;
  const int sphere = !ellipsoid && m->radius > 0.0;
  const double ia = ellipsoid ? 1.0 / m->axis_a : 0.0, ib = ellipsoid ? 1.0 / m->axis_b : 0.0,
               ic = ellipsoid ? 1.0 / m->axis_c : 0.0;
  sss_mc_photon out;
  out.exit_x = 0.0;
  out.exit_y = 0.0;
  out.exit_z = 0.0;
  out.exit_distance = -1.0;
  out.exit_weight = 0.0;
  out.absorbed = 0.0;
  out.lost = 0.0;
  out.roulette = 0.0;
  out.specular = 0.0;
  sss_mc_ray entry = {0.0, 0.0, ellipsoid ? m->axis_c : sphere ? m->radius : 0.0, 0.0, 0.0, -1.0}; /* the pencil */
  if (m->light == SSS_MC_LIGHT_DIRECTIONAL &&
      !(ellipsoid ? sss_mc_ellipsoid_entry(m, &rng, &entry)
                  : sss_mc_directional_entry(m->radius, m->eta, &rng, &entry))) {
    out.specular = 1.0;
    return out;
  }
  double x = entry.x, y = entry.y, z = entry.z;
  double ux = entry.ux, uy = entry.uy, uz = entry.uz, w = 1.0;
  for (sss_u32 n = 0; n < m->max_interactions; ++n) {
    const double step = -log(sss_uniform(&rng)) / sigma_t;
    /* Distance to the boundary along u, and the outward normal there. */
    double to_boundary;
    if (ellipsoid) { /* |p' + t u'|² = 1 in the coordinates scaled to the unit sphere */
      const double px = x * ia, py = y * ib, pz = z * ic, qx = ux * ia, qy = uy * ib, qz = uz * ic;
      const double qq = qx * qx + qy * qy + qz * qz, pq = px * qx + py * qy + pz * qz;
      const double pp = px * px + py * py + pz * pz;
      to_boundary = (-pq + sqrt(fmax(pq * pq - qq * (pp - 1.0), 0.0))) / qq;
    } else if (sphere) {
      const double pu = x * ux + y * uy + z * uz, pp = x * x + y * y + z * z;
      const double disc = pu * pu - (pp - m->radius * m->radius);
      to_boundary = -pu + sqrt(fmax(disc, 0.0));
    } else {
      to_boundary = uz > 0.0 ? -z / uz : INFINITY;
    }
    if (step < to_boundary) {
      x += step * ux;
      y += step * uy;
      z += step * uz;
      out.absorbed += w * (1.0 - albedo);
      w *= albedo;
      sss_scatter(&ux, &uy, &uz, m->g, &rng);
      if (w < m->roulette_threshold) {
        if (sss_uniform(&rng) < m->roulette_survival) {
          out.roulette += w * (1.0 / m->roulette_survival - 1.0);
          w /= m->roulette_survival;
        } else {
          out.roulette -= w;
          return out;
        }
      }
      continue;
    }
    /* At the boundary: reflect (the free path is memoryless: draw a new one) or leave. */
    x += to_boundary * ux;
    y += to_boundary * uy;
    z += to_boundary * uz;
    double nx = 0.0, ny = 0.0, nz = 1.0;
    if (ellipsoid) {
      nx = x * ia * ia;
      ny = y * ib * ib;
      nz = z * ic * ic;
      const double inv = 1.0 / sqrt(nx * nx + ny * ny + nz * nz);
      nx *= inv;
      ny *= inv;
      nz *= inv;
    } else if (sphere) {
      const double inv = 1.0 / sqrt(x * x + y * y + z * z);
      nx = x * inv;
      ny = y * inv;
      nz = z * inv;
    } else {
      z = 0.0;
    }
    const double cos_i = ux * nx + uy * ny + uz * nz;
    if (sss_uniform(&rng) < sss_fresnel_out(m->eta, cos_i)) {
      ux -= 2.0 * cos_i * nx;
      uy -= 2.0 * cos_i * ny;
      uz -= 2.0 * cos_i * nz;
      if (sphere) { /* back onto the sphere, so rounding cannot carry the photon outside */
        const double s = m->radius / sqrt(x * x + y * y + z * z);
        x *= s;
        y *= s;
        z *= s;
      } else if (ellipsoid) { /* the same onto the ellipsoid, along the scaled radius */
        const double s = 1.0 / sqrt(x * x * ia * ia + y * y * ib * ib + z * z * ic * ic);
        x *= s;
        y *= s;
        z *= s;
      }
      continue;
    }
    out.exit_weight = w;
    out.exit_x = x;
    out.exit_y = y;
    out.exit_z = z;
    out.exit_distance = sphere ? m->radius * acos(fmin(1.0, fmax(-1.0, nz))) : sqrt(x * x + y * y);
    return out;
  }
  out.lost = w;
  return out;
}

#endif
