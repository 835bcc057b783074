# cmake -DLCM_GEN=... -DSOURCE=x_t.lcm -DOUT_DIR=... -DHEADER=.../legd_msgs/x_t.hpp -P run_lcm_gen.cmake
# Runs lcm-gen on one .lcm file and checks that it wrote the header the build expects:
# lcm-gen names its output after the struct, not the file, so a mismatch would otherwise
# surface only as a missing #include in some consumer.
file(REMOVE ${HEADER})
execute_process(
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${OUT_DIR} ${SOURCE}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "lcm-gen failed on ${SOURCE}")
endif()
if(NOT EXISTS ${HEADER})
  message(FATAL_ERROR
    "lcm-gen did not write ${HEADER}: ${SOURCE} must declare exactly the struct its file "
    "is named after, in the package the build expects (see lcmtypes/README.md)")
endif()
