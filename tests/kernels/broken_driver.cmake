# A broken OpenCL driver: a fake ICD whose platform query aborts (or, in mode hang, never
# returns), registered through OCL_ICD_VENDORS, which ocl-icd 2.3 reads, when it names a
# directory, in place of /etc/OpenCL/vendors: each *.icd file there holds a library's path
# on its first line. Every command that may touch OpenCL must finish on the CPU, saying why.
add_library(sss_fake_icd MODULE ${CMAKE_CURRENT_LIST_DIR}/fake_icd/fake_icd.c)
set_target_properties(sss_fake_icd PROPERTIES
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_icd)
set(sss_fake_vendors ${CMAKE_CURRENT_BINARY_DIR}/fake_icd/vendors)
file(GENERATE OUTPUT ${sss_fake_vendors}/sss-fake.icd CONTENT "$<TARGET_FILE:sss_fake_icd>\n")

foreach(mode abort hang)
  add_test(NAME broken_driver.${mode}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/broken_driver_test.sh ${mode} ${sss_fake_vendors}
            $<TARGET_FILE:sss-explorer> $<TARGET_FILE:sss-bench>
            $<TARGET_FILE:sss-opencl-tests> $<TARGET_FILE:sss-tests>)
  # Each command is seconds at most (hang: plus the 1 s time limit); 300 s only catches a
  # probe that never gives up.
  set_tests_properties(broken_driver.${mode} PROPERTIES TIMEOUT 300)
endforeach()
