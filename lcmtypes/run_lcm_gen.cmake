# cmake -DLCM_GEN=... -DSOURCE=x_t.lcm -DOUT_DIR=... -DHEADER=.../legd_msgs/x_t.hpp -P run_lcm_gen.cmake
# Runs lcm-gen on one .lcm file and checks that it wrote the header the build expects:
# lcm-gen names its output after the struct, not the file, so a mismatch would otherwise
# surface only as a missing #include in some consumer.
#
# Then it hardens the generated decode (lcmtypes/README.md, "Receiving safely"), because
# lcm-gen 1.3.1 trusts the length fields of what it decodes:
#   - a string's int32 length is only checked against the bytes left: 0 or a negative
#     length reaches std::string::assign(p, length - 1) (std::length_error; INT_MIN - 1
#     is a signed overflow, found by the fuzzer under UBSan);
#   - a string may hold a NUL byte, which encode() cannot write (it writes strlen + 1
#     bytes but getEncodedSize() counts size() + 1): the daemon's refusal of a param_set_t
#     named "a\0b" echoed the name, and the ack it published ended in bytes encode() had
#     not written (found by fuzz_lcm_intake);
#   - an array's count goes straight into std::vector::resize (a count of 2^29 asks for
#     4 GiB, a negative one throws), and __*_decode_array computes count * element size
#     in an int, which wraps for counts above 2^28 and then reads past the buffer.
# Each string decode gets `length < 1 ||` in front of its bounds check and a check that
# no NUL is inside, and each resize a
# check that the count is >= 0, no more than the bytes left (every element takes at least
# one) and below 2^28; a message failing them decodes as -1 like any other bad message.
# If lcm-gen's output does not have the expected shape (another lcm version), the build
# stops here rather than use unhardened code.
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

file(READ ${HEADER} text)
string(REGEX MATCHALL "\\.assign\\(" assigns "${text}")
string(REGEX MATCHALL "\\.resize\\(" resizes "${text}")
list(LENGTH assigns num_strings)
list(LENGTH resizes num_arrays)

set(length "[A-Za-z0-9_]+")
string(REGEX REPLACE "if\\((${length}) > maxlen - pos\\) return -1;"
       "if(\\1 < 1 || \\1 > maxlen - pos) return -1;  /* legd: length >= 1 */\n    if(std::char_traits<char>::find(((const char*)buf) + offset + pos, \\1 - 1, 0) != nullptr) return -1;  /* legd: no NUL inside */"
       text "${text}")
set(count "this->[A-Za-z0-9_]+")
set(vector "this->[A-Za-z0-9_]+(\\[[A-Za-z0-9_]+\\])*")
string(REGEX REPLACE "\n([ ]*)(${vector})\\.resize\\((${count})\\);"
       "\n\\1if(\\4 < 0 || \\4 > maxlen - pos || \\4 > 0x0FFFFFFF) return -1;  /* legd: count */\n\\1\\2.resize(\\4);"
       text "${text}")

string(REGEX MATCHALL "legd: length >= 1" strings_checked "${text}")
string(REGEX MATCHALL "legd: no NUL inside" nuls_checked "${text}")
list(LENGTH nuls_checked num_nuls_checked)
if(NOT num_nuls_checked EQUAL num_strings)
  message(FATAL_ERROR "run_lcm_gen.cmake: ${HEADER}: ${num_nuls_checked} of ${num_strings} string decodes "
                      "check for a NUL inside: adapt the patterns to this lcm-gen's output")
endif()
string(REGEX MATCHALL "legd: count" arrays_checked "${text}")
list(LENGTH strings_checked num_strings_checked)
list(LENGTH arrays_checked num_arrays_checked)
if(NOT num_strings_checked EQUAL num_strings OR NOT num_arrays_checked EQUAL num_arrays)
  message(FATAL_ERROR
    "run_lcm_gen.cmake: ${HEADER}: hardened ${num_strings_checked} of ${num_strings} string "
    "decodes and ${num_arrays_checked} of ${num_arrays} array decodes; lcm-gen's output is "
    "not what this script expects (lcm-gen 1.3.1), so it cannot be made safe to decode "
    "untrusted bytes. Adapt the patterns in lcmtypes/run_lcm_gen.cmake.")
endif()
file(WRITE ${HEADER} "${text}")
