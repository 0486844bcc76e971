/* A broken OpenCL driver for the broken-driver tests. ocl-icd's loader dlopens it, looks up
 * clGetExtensionFunctionAddress and clGetPlatformInfo (it skips an ICD without them), asks
 * the former for clIcdGetPlatformIDsKHR and calls that to count platforms: here it aborts,
 * as PoCL 3.1 does where it cannot read the CPU topology, or with SSS_FAKE_ICD_MODE=hang
 * it never returns. Own prototypes: the CL headers declare these with other linkage. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define EXPORT __attribute__((visibility("default")))

EXPORT int32_t clIcdGetPlatformIDsKHR(uint32_t num_entries, void** platforms,
                                      uint32_t* num_platforms) {
  (void)num_entries;
  (void)platforms;
  (void)num_platforms;
  const char* mode = getenv("SSS_FAKE_ICD_MODE");
  if (mode && strcmp(mode, "hang") == 0) {
    fprintf(stderr, "fake ICD: hanging in clIcdGetPlatformIDsKHR\n");
    for (;;) pause();
  }
  fprintf(stderr, "fake ICD: Not enough memory to run on this device\n");
  abort();
}

EXPORT void* clGetExtensionFunctionAddress(const char* name) {
  union {  /* a function as void*, without ISO C's complaint about the cast */
    int32_t (*function)(uint32_t, void**, uint32_t*);
    void* object;
  } address;
  address.function = clIcdGetPlatformIDsKHR;
  return name && strcmp(name, "clIcdGetPlatformIDsKHR") == 0 ? address.object : NULL;
}

/* Never reached: no platform is ever returned. CL_INVALID_PLATFORM. */
EXPORT int32_t clGetPlatformInfo(void* platform, uint32_t name, size_t size, void* value,
                                 size_t* size_ret) {
  (void)platform;
  (void)name;
  (void)size;
  (void)value;
  (void)size_ret;
  return -32;
}
